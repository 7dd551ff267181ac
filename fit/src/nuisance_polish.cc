#include "aerofit/fit/nuisance_polish.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "aerofit/core/error.h"
#include "aerofit/fit/bounded_solve.h"
#include "aerofit/fit/fit_problem.h"
#include "aerofit/fit/launch_parameters.h"
#include "parallel.h"

namespace aerofit {
namespace {

// A flight's chi-square moves by less than this: not worth replacing its
// nuisances (the pooled solve's own rounding).
constexpr double kFlightChi2Tolerance = 1e-3;

// 2 x the cost of a flight's residual blocks (observations and priors) at
// the problem's current values; infinite when an evaluation fails.
double FlightChi2(FitProblem* problem, const std::vector<ceres::ResidualBlockId>& blocks) {
  double sum = 0.0;
  for (ceres::ResidualBlockId id : blocks) {
    double cost = 0.0;
    if (!problem->problem().EvaluateResidualBlock(id, true, &cost, nullptr, nullptr) ||
        !std::isfinite(cost)) {
      return std::numeric_limits<double>::infinity();
    }
    sum += 2.0 * cost;
  }
  return sum;
}

// What one flight's fits from its starts gave.
struct FlightPolish {
  bool has_free = false;
  bool failed = false;
  std::vector<std::optional<std::vector<double>>> fitted;  // by start
  std::vector<PolishStart> start_of;
  long simulations = 0;
};

// Flight k's free nuisances refitted alone from each start, the shared
// blocks held at the pooled values.
FlightPolish PolishFlight(const FitProblem& pooled, int k, const FitSettings& settings) {
  FlightPolish out;
  const FitFlight& ff = pooled.flights()[k];
  const ParameterBlock& launch = pooled.launch(k);
  FitSettings one = settings;
  one.free.clear();
  for (int i = 0; i < launch.size(); ++i) {
    // Unprefixed: the flight-alone problem has this flight only.
    if (launch.free[i]) one.free.push_back(LaunchIndexName(i));
  }
  if (one.free.empty()) return out;
  out.has_free = true;
  one.bootstrap = 0;
  one.threads = 1;
  one.verbose = false;
  one.polish_nuisances = false;
  if (!one.magnus_law) one.magnus_law = pooled.magnus_law();

  // The file's cameras and facts, with only this flight.
  Observations alone;
  alone.file = ff.file->file;
  alone.cameras = ff.file->cameras;
  alone.camera_index = ff.file->camera_index;
  alone.camera_priors = ff.file->camera_priors;
  alone.scene_facts = ff.file->scene_facts;
  alone.flights = {*ff.observations};
  // Named: a FitProblem keeps pointers into its observations.
  const std::vector<Observations> files = {std::move(alone)};
  int file_index = -1;
  for (std::size_t f = 0; f < pooled.files().size(); ++f) {
    if (pooled.files()[f] == ff.file) file_index = static_cast<int>(f);
  }

  // The starts' launch blocks (kGiven: the problem's own, nullopt here).
  std::vector<std::pair<PolishStart, std::optional<std::vector<double>>>> starts = {
      {PolishStart::kPooled, launch.value}, {PolishStart::kGiven, std::nullopt}};
  const SpinPrior* prior = ff.observations->spin_prior ? &*ff.observations->spin_prior : nullptr;
  if (prior && launch.free[kSpinX] && launch.free[kSpinY] && launch.free[kSpinZ] &&
      prior->value.norm() > 0.0) {
    // The measured vector, and the axis turned to cover the sphere: a
    // flight whose data disagree with its measured axis (the SpinDOE
    // flights 50-125 degrees off) has minima far from it, which a descent
    // from the measured axis need not reach.
    const Eigen::Vector3d w = prior->value;
    Eigen::Vector3d p1 = w.unitOrthogonal() * w.norm();
    Eigen::Vector3d p2 = w.normalized().cross(p1);
    const Eigen::Vector3d axes[6] = {w, -w, p1, -p1, p2, -p2};
    for (int a = 0; a < 6; ++a) {
      std::vector<double> v = launch.value;
      for (int i = 0; i < 3; ++i) v[kSpinX + i] = axes[a][i];
      starts.emplace_back(a == 0 ? PolishStart::kMeasuredSpin : PolishStart::kTurnedSpin, v);
    }
  }

  out.fitted.resize(starts.size());
  for (std::size_t s = 0; s < starts.size(); ++s) {
    out.start_of.push_back(starts[s].first);
    try {
      FitProblem problem(files, one);
      // The shared blocks at the pooled values, by key (coefficients) and
      // by camera (a pooled key may carry the file's number).
      for (int b = 0; b < problem.coefficient_block_count(); ++b) {
        ParameterBlock& c = problem.blocks()[b];
        const ParameterBlock* p = pooled.coefficients(c.key);
        if (!p || p->size() != c.size()) throw WorkError("no pooled block " + c.key);
        std::copy(p->value.begin(), p->value.end(), c.value.begin());
      }
      for (int b = problem.first_camera(); b < static_cast<int>(problem.blocks().size()); ++b) {
        ParameterBlock& c = problem.blocks()[b];
        const int pb = pooled.camera_block(file_index, c.camera);
        if (pb < 0) throw WorkError("no pooled camera " + c.key);
        std::copy(pooled.blocks()[pb].value.begin(), pooled.blocks()[pb].value.end(),
                  c.value.begin());
      }
      ParameterBlock& l = problem.launch(0);
      const auto& start = starts[s].second;
      if (start) std::copy(start->begin(), start->end(), l.value.begin());
      if (!start && std::equal(l.value.begin(), l.value.end(), launch.value.begin())) {
        continue;  // the given launch is where the pooled solve left it
      }
      BoundedSolver solver(&problem, one);
      solver.Solve();
      out.simulations += problem.counter().simulations.load();
      if (solver.summary().IsSolutionUsable()) out.fitted[s] = l.value;
    } catch (const std::exception&) {
      // InputError (a flight the alone problem refuses) or WorkError (a
      // start that sends the flight astray): this start gives nothing.
      out.failed = true;
    }
  }
  return out;
}

}  // namespace

const char* PolishStartName(PolishStart s) {
  switch (s) {
    case PolishStart::kPooled:
      return "pooled";
    case PolishStart::kGiven:
      return "given";
    case PolishStart::kMeasuredSpin:
      return "measured_spin";
    case PolishStart::kTurnedSpin:
      return "turned_spin";
  }
  return "?";
}

PolishRound PolishNuisances(FitProblem* problem, const FitSettings& settings, int threads) {
  PolishRound round;
  round.chi2_before = 2.0 * problem->Cost();
  const int n = static_cast<int>(problem->flights().size());
  std::vector<FlightPolish> fits(n);
  ParallelFor(n, threads > 0 ? threads : DefaultThreads(),
              [&](int k) { fits[k] = PolishFlight(*problem, k, settings); });

  // Each candidate judged in the pooled problem itself (its robust weights,
  // its priors), one flight at a time: only that flight's blocks change.
  std::vector<std::vector<ceres::ResidualBlockId>> blocks_of(n);
  for (const ResidualBlock& r : problem->residual_blocks()) {
    if (r.flight >= 0) blocks_of[r.flight].push_back(r.id);
  }
  for (int k = 0; k < n; ++k) {
    const FlightPolish& f = fits[k];
    if (!f.has_free) continue;
    ++round.flights;
    round.failed += f.failed;
    round.simulations += f.simulations;
    ParameterBlock& launch = problem->launch(k);
    const std::vector<double> pooled = launch.value;
    double best = FlightChi2(problem, blocks_of[k]);
    int best_start = -1;
    std::vector<double> best_value = pooled;
    for (std::size_t s = 0; s < f.fitted.size(); ++s) {
      if (!f.fitted[s]) continue;
      std::copy(f.fitted[s]->begin(), f.fitted[s]->end(), launch.value.begin());
      const double chi2 = FlightChi2(problem, blocks_of[k]);
      if (chi2 < best - kFlightChi2Tolerance) {
        best = chi2;
        best_start = static_cast<int>(f.start_of[s]);
        best_value = *f.fitted[s];
      }
    }
    std::copy(best_value.begin(), best_value.end(), launch.value.begin());
    if (best_start >= 0) {
      ++round.moved;
      ++round.moved_from[best_start];
    }
  }
  problem->counter().simulations += round.simulations;
  round.chi2_polished = 2.0 * problem->Cost();
  round.chi2_solved = round.chi2_polished;
  return round;
}

}  // namespace aerofit
