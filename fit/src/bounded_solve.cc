#include "aerofit/fit/bounded_solve.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aerofit/fit/fit_problem.h"
#include "aerofit/fit/launch_parameters.h"
#include "parallel.h"

namespace aerofit {
namespace {

constexpr double kAtBound = 1e-12;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

ceres::CallbackReturnType NegligibleProgressCallback::operator()(
    const ceres::IterationSummary& it) {
  if (it.iteration == 0 || !it.step_is_valid) return ceres::SOLVER_CONTINUE;
  // What the model predicted the step would gain (relative_decrease is the
  // actual gain over the predicted one), accepted or not.
  const double predicted =
      it.relative_decrease != 0.0 ? it.cost_change / it.relative_decrease : kInfinity;
  const bool small_gain = it.step_is_successful && it.cost_change >= 0.0 &&
                          it.cost_change < kCostChange && it.relative_decrease > 0.25;
  const bool small_prediction = predicted >= 0.0 && predicted < kCostChange;
  const bool small = it.cost > 1.0 && (small_gain || small_prediction);
  small_steps_ = small ? small_steps_ + 1 : 0;
  return small_steps_ >= 2 ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
}

BoundedSolver::BoundedSolver(FitProblem* problem, const FitSettings& settings)
    : problem_(problem), bound_hit_([this] { return AnyAtBound(); }) {
  large_ = static_cast<int>(problem_->FreeParameters().size()) > kLargeProblem;
  options_.linear_solver_type = ceres::DENSE_QR;
  options_.max_num_iterations = settings.max_iterations;
  // Tighter tolerances only chase rounding and, on adaptive steps, the
  // controller's discrete decisions (docs/MODEL_NOTES.md).
  options_.function_tolerance = 1e-9;
  options_.gradient_tolerance = 1e-12;
  options_.parameter_tolerance = 1e-8;
  // A large problem (hundreds of flights) evaluates its residual blocks on
  // `threads` threads: the flights' simulations are independent, and each
  // residual block owns its cache (cached_cost_function.h). A small one
  // stays on one thread, where the threads' start-up would cost more than
  // they save, and its sums keep the same order from run to run.
  options_.num_threads = large_ ? (settings.threads > 0 ? settings.threads : DefaultThreads()) : 1;
  options_.max_num_line_search_step_size_iterations = 0;
  // Gauss-Newton steps from the first iteration: with Jacobi scaling a
  // radius of 1e8 damps every direction by 1e-8 of its own curvature.
  // Ceres' default (1e4) damped the weakest directions of a disc's fit
  // (condition ~2500) so much that it took some 10 iterations, each a flight
  // with Jets, for the radius to grow out of the way (docs/PERFORMANCE.md,
  // "The fits"). A step that fails halves the radius, and costs one
  // evaluation without Jets.
  options_.initial_trust_region_radius = kInitialTrustRegionRadius;
  options_.minimizer_progress_to_stdout = settings.verbose;
  options_.update_state_every_iteration = true;
  options_.callbacks = {&bound_hit_, &negligible_};
}

bool BoundedSolver::converged() const {
  return summary_.termination_type == ceres::CONVERGENCE ||
         summary_.termination_type == ceres::USER_SUCCESS;
}

void BoundedSolver::ConfigureLinearSolver() {
  options_.linear_solver_type = ceres::DENSE_QR;
  options_.linear_solver_ordering.reset();
  if (!large_) return;
  ceres::Problem& p = problem_->problem();
  auto variable = [&](const ParameterBlock& b) {
    return p.HasParameterBlock(b.data()) && !p.IsParameterBlockConstant(b.data());
  };
  int variable_launch = 0, variable_coef = 0;
  for (const ParameterBlock& b : problem_->blocks()) {
    (b.kind == BlockKind::kLaunch ? variable_launch : variable_coef) += variable(b);
  }
  if (variable_launch == 0) return;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (ParameterBlock& b : problem_->blocks()) {
    if (p.HasParameterBlock(b.data())) {
      ordering->AddElementToGroup(b.data(), b.kind == BlockKind::kLaunch ? 0 : 1);
    }
  }
  options_.linear_solver_type = variable_coef ? ceres::DENSE_SCHUR : ceres::SPARSE_NORMAL_CHOLESKY;
  if (variable_coef) options_.linear_solver_ordering = ordering;
}

// Ceres ends a solve when |dx| <= (|x| + tol) tol, with |x| the norm of the
// whole state (the fixed entries of a partly free block included). A law's
// parameter in units of the Reynolds number (a drag crisis at Re 1.1e5, its
// width 2e3) made that 1e-3 for every parameter, so a fit stopped 4 of its
// sigmas short of the minimum: with coefficient entries that large, the
// tolerance is the one the state without them would have. Other fits keep
// the tolerance as it was, bit for bit.
void BoundedSolver::ScaleParameterTolerance() {
  constexpr double kTolerance = 1e-8, kLargeEntry = 1e3;
  double all = 0.0, without_large = 0.0;
  ceres::Problem& p = problem_->problem();
  for (const ParameterBlock& b : problem_->blocks()) {
    if (!p.HasParameterBlock(b.data()) || p.IsParameterBlockConstant(b.data())) continue;
    for (int i = 0; i < b.size(); ++i) {
      const double v2 = b.value[i] * b.value[i];
      all += v2;
      if (b.kind != BlockKind::kCoefficients || std::abs(b.value[i]) <= kLargeEntry) {
        without_large += v2;
      }
    }
  }
  options_.parameter_tolerance = kTolerance;
  if (all == without_large) return;
  const double x = std::sqrt(all);
  const double threshold = (std::sqrt(without_large) + kTolerance) * kTolerance;
  // The root of (x + tol) tol = threshold.
  options_.parameter_tolerance = 2.0 * threshold / (x + std::sqrt(x * x + 4.0 * threshold));
}

void BoundedSolver::Run() {
  ConfigureLinearSolver();
  ScaleParameterTolerance();
  negligible_.Reset();
  ceres::Solve(options_, &problem_->problem(), &summary_);
  iterations_ += static_cast<int>(summary_.iterations.size());
}

bool BoundedSolver::AnyAtBound() const {
  for (int b = 0; b < problem_->coefficient_block_count(); ++b) {
    const ParameterBlock& c = problem_->blocks()[b];
    for (int i = 0; i < c.size(); ++i) {
      if (c.free[i] && !c.held[i] && c.BoundedAtZero(i) && c.value[i] <= kAtBound) return true;
    }
  }
  return false;
}

bool BoundedSolver::HoldBounds() {
  bool changed = false;
  for (int b = 0; b < problem_->coefficient_block_count(); ++b) {
    ParameterBlock& c = problem_->blocks()[b];
    bool block_changed = false;
    for (int i = 0; i < c.size(); ++i) {
      if (c.free[i] && !c.held[i] && c.BoundedAtZero(i) && c.value[i] <= kAtBound) {
        c.value[i] = 0.0;
        c.held[i] = true;
        block_changed = true;
      }
    }
    if (block_changed) problem_->ApplyFreeMask(c);
    changed |= block_changed;
  }
  return changed;
}

bool BoundedSolver::ReleaseWhereTheCostFalls() {
  // The probe: a small step up from 0, on the scale of the start value of
  // that coefficient in the block's first flight.
  bool released = false;
  for (int b = 0; b < problem_->coefficient_block_count(); ++b) {
    ParameterBlock& c = problem_->blocks()[b];
    std::vector<double> start(c.size(), 0.0);
    for (const FitFlight& f : problem_->flights()) {
      if (f.block == c.key) {
        start = CoefficientBlockOf(f.observations->scenario);
        break;
      }
    }
    for (int i = 0; i < c.size(); ++i) {
      if (!c.held[i]) continue;
      const double base = problem_->Cost();
      c.value[i] = 1e-4 * std::max(1e-2, std::abs(start[i]));
      if (problem_->Cost() < base) {
        c.held[i] = false;
        released = true;
        problem_->ApplyFreeMask(c);
      } else {
        c.value[i] = 0.0;
      }
    }
  }
  return released;
}

void BoundedSolver::Solve() {
  int free_coefficients = 0;
  for (int b = 0; b < problem_->coefficient_block_count(); ++b) {
    free_coefficients += problem_->blocks()[b].CountFree();
  }
  for (int round = 0; round <= free_coefficients; ++round) {
    Run();
    if (!summary_.IsSolutionUsable()) return;
    if (!HoldBounds()) break;
  }
  if (ReleaseWhereTheCostFalls()) Run();
}

std::vector<std::string> BoundedSolver::ReleaseHeld() {
  std::vector<std::string> warnings;
  for (int b = 0; b < problem_->coefficient_block_count(); ++b) {
    ParameterBlock& c = problem_->blocks()[b];
    bool any = false;
    for (int i = 0; i < c.size(); ++i) {
      if (!c.held[i]) continue;
      warnings.push_back(c.ParameterName(i) +
                         " is at its lower bound 0 (the data push it below 0): its sigma is "
                         "that of the unconstrained problem");
      c.held[i] = false;
      any = true;
    }
    if (any) problem_->ApplyFreeMask(c);
  }
  return warnings;
}

}  // namespace aerofit
