// The solver's negligible-progress stop (bounded_solve.h): it ends a solve
// whose steps are small and shrinking, or whose model predicts almost
// nothing, and lets a solve that creeps along a valley at a steady small
// gain go on.
#include "aerofit/fit/bounded_solve.h"

#include <gtest/gtest.h>

#include <vector>

namespace aerofit {
namespace {

ceres::IterationSummary Step(int iteration, double cost, double gain, double ratio, bool accepted) {
  ceres::IterationSummary it;
  it.iteration = iteration;
  it.cost = cost;
  it.cost_change = gain;
  it.relative_decrease = ratio;
  it.step_is_valid = true;
  it.step_is_successful = accepted;
  return it;
}

// The iteration at which the callback ends the solve, or -1.
int StopsAt(const std::vector<ceres::IterationSummary>& steps) {
  NegligibleProgressCallback callback;
  callback.Reset();
  for (const ceres::IterationSummary& it : steps) {
    if (callback(it) == ceres::SOLVER_TERMINATE_SUCCESSFULLY) return it.iteration;
  }
  return -1;
}

TEST(NegligibleProgress, EndsASolveWhoseGainsShrink) {
  // The paper's frisbee fit's last steps (cost units, chi2 / 2).
  const std::vector<ceres::IterationSummary> steps = {
      Step(0, 40.0, 0.0, 0.0, true),           Step(1, 36.0, 4.0, 0.8, true),
      Step(2, 35.817, 0.01224, 0.766, true),   Step(3, 35.814, 0.002138, 0.945, true),
      Step(4, 35.814, 0.0006078, 0.891, true), Step(5, 35.814, 0.0001, 0.9, true)};
  EXPECT_EQ(StopsAt(steps), 4);
}

TEST(NegligibleProgress, LetsASolveCreepingAtASteadyGainGoOn) {
  // Accepted steps of a steady 0.008-0.009 (below the 0.01 threshold) with
  // good ratios: a long valley at a small trust region, 100 such steps
  // worth 0.85 in cost, not a minimum.
  std::vector<ceres::IterationSummary> steps = {Step(0, 16500.0, 0.0, 0.0, true)};
  double cost = 16404.0;
  for (int i = 1; i <= 100; ++i) {
    const double gain = i % 2 ? 0.009 : 0.008;
    cost -= gain;
    steps.push_back(Step(i, cost, gain, 0.7, true));
  }
  EXPECT_EQ(StopsAt(steps), -1);
}

TEST(NegligibleProgress, EndsOnTwoStepsWhoseModelPredictsAlmostNothing) {
  // Near a rough minimum: rejected steps whose model predicted 0.005 (the
  // ratio is noise), as on a disc's fit.
  const std::vector<ceres::IterationSummary> steps = {
      Step(0, 35.9, 0.0, 0.0, true), Step(1, 35.83, 0.07, 0.8, true),
      Step(2, 35.83, -0.002, -0.4, false), Step(3, 35.83, -0.002, -0.4, false)};
  EXPECT_EQ(StopsAt(steps), 3);
}

TEST(NegligibleProgress, NoiseFreeDataAreLeftToCeresTolerances) {
  // Cost below 1: the rule does not apply.
  const std::vector<ceres::IterationSummary> steps = {
      Step(0, 0.5, 0.0, 0.0, true), Step(1, 0.1, 0.004, 0.9, true),
      Step(2, 0.099, 0.001, 0.9, true), Step(3, 0.0989, 0.0001, 0.9, true)};
  EXPECT_EQ(StopsAt(steps), -1);
}

}  // namespace
}  // namespace aerofit
