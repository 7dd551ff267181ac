// The solve of a fit (phase 2 of FitObservations, fit.h): Ceres'
// Levenberg-Marquardt with the coefficients' lower bounds held by an active
// set, and stopping rules for noisy data.
//
// Bounds: Ceres projects steps onto the bounds, which crawls when the optimum
// lies on one (the unconstrained step keeps pointing outside). A coefficient
// that reaches 0 ends the solve (BoundHit), is held at 0 and the rest solved
// freely; at the end a held coefficient is released if raising it lowers the
// cost (the KKT condition), and the solve runs once more.
//
// No line search after trust-region steps: with bounds Ceres follows each
// step by one, whose gradient costs a simulation with Jets per iteration (a
// third of a disc fit's time); the active set already keeps the bounds.
//
// Many flights: each residual block sees one launch block and one coefficient
// block, the structure of bundle adjustment; the Schur complement eliminates
// the launch blocks, so a step costs about the flights' own small problems
// plus one of the coefficients' size.
#ifndef AEROFIT_FIT_BOUNDED_SOLVE_H_
#define AEROFIT_FIT_BOUNDED_SOLVE_H_

#include <ceres/ceres.h>

#include <functional>
#include <string>
#include <vector>

#include "aerofit/fit/fit.h"

namespace aerofit {

class FitProblem;

// Ends a solve (with success) when a free coefficient reaches its bound.
class BoundHitCallback : public ceres::IterationCallback {
 public:
  explicit BoundHitCallback(std::function<bool()> hit) : hit_(std::move(hit)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return hit_() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  std::function<bool()> hit_;
};

// Ends a solve (with success) once progress is statistically negligible:
// two successive steps each worth less than 0.02 in chi2, so the estimates
// move by about 0.1 sigma or less per step. A step is worth that little when
// it was accepted, predicted fairly by the model (ratio > 0.25) and lowered
// chi2 by less than 0.02; or when the model itself predicted less than 0.02,
// whether the step was accepted or not: near the minimum of a disc's fit
// the cost is rough at the 1e-3 level (the cells' lift sign), the ratios of
// such steps are noise, and the solver took another 5-15 flights with Jets
// to find two fair ones. Ceres' own tests are relative to the cost and the
// parameters; on noisy data (chi2 of order the number of residuals) they
// keep the solver chasing changes far below the noise (and with the
// centroid lift sign, chi2 itself is rough by 0.01-0.05 on a spinning disc;
// docs/MODEL_NOTES.md). Only when cost > 1: noise-free data (cost -> 0)
// still converge to Ceres' tolerances.
class NegligibleProgressCallback : public ceres::IterationCallback {
 public:
  static constexpr double kCostChange = 1e-2;  // cost = chi2 / 2
  void Reset() { small_steps_ = 0; }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override;

 private:
  int small_steps_ = 0;
};

// The solver's first trust-region radius (bounded_solve.cc).
constexpr double kInitialTrustRegionRadius = 1e8;

class BoundedSolver {
 public:
  BoundedSolver(FitProblem* problem, const FitSettings& settings);

  // Solves to convergence with the active set (above). May be called again
  // after the robust weights change.
  void Solve();
  const ceres::Solver::Summary& summary() const { return summary_; }
  int iterations() const { return iterations_; }  // over every Solve
  // USER_SUCCESS is NegligibleProgressCallback (a bound hit is always
  // followed by another solve).
  bool converged() const;

  // Holding at the bound was a solver aid: releases every held coefficient
  // so that the analysis sees every free one again (an undetermined one is
  // named as such, a determined one at 0 gets the sigma of the
  // unconstrained problem). Returns a warning for each.
  std::vector<std::string> ReleaseHeld();

 private:
  void Run();
  void ConfigureLinearSolver();
  void ScaleParameterTolerance();
  bool AnyAtBound() const;
  bool HoldBounds();
  bool ReleaseWhereTheCostFalls();

  FitProblem* problem_;
  bool large_ = false;
  ceres::Solver::Options options_;
  ceres::Solver::Summary summary_;
  int iterations_ = 0;
  BoundHitCallback bound_hit_;
  NegligibleProgressCallback negligible_;
};

}  // namespace aerofit

#endif  // AEROFIT_FIT_BOUNDED_SOLVE_H_
