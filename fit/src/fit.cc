#include "aerofit/fit/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <tuple>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/bootstrap.h"
#include "aerofit/fit/bounded_solve.h"
#include "aerofit/fit/classical_estimate.h"
#include "aerofit/fit/covariance_report.h"
#include "aerofit/fit/fit_problem.h"
#include "aerofit/fit/fit_report.h"
#include "aerofit/fit/identifiability.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/nuisance_polish.h"
#include "aerofit/fit/robust_reweighting.h"
#include "aerofit/fit/sandwich_covariance.h"
#include "aerofit/fit/spin_prior_residual.h"
#include "aerofit/fit/static_fit.h"
#include "report_format.h"

namespace aerofit {

using report::Fmt;

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Chi-square and each flight's residuals (RMS in the observations' units,
// and each pixel's), from the residuals in sigmas with the robust weights
// removed.
void SetResiduals(const FitProblem& problem, const std::vector<std::vector<double>>& normalised,
                  FitResult* out) {
  out->chi2 = 0.0;
  for (const std::vector<double>& block : normalised) {
    for (double r : block) out->chi2 += r * r;
  }
  for (std::size_t k = 0; k < problem.flights().size(); ++k) {
    const FlightObservations& f = *problem.flights()[k].observations;
    FlightFitResiduals fr;
    fr.name = f.name;
    double sum[kResidualQuantityCount] = {};  // by ResidualQuantity
    int count[kResidualQuantityCount] = {};
    for (std::size_t b = 0; b < normalised.size(); ++b) {
      const ResidualBlock& r = problem.residual_blocks()[b];
      if (r.flight != static_cast<int>(k) || r.kind == ObservationKind::kPrior) continue;
      for (int j = 0; j < r.num_residuals(); ++j) {
        const double z = normalised[b][j];
        fr.chi2 += z * z;
        const int q = static_cast<int>(r.quantity[j]);
        sum[q] += (z * r.sigma[j]) * (z * r.sigma[j]);
        ++count[q];
      }
      if (r.kind != ObservationKind::kPixels) continue;
      // Per frame: u, v (and the size) residuals in pixels.
      const std::string camera = problem.blocks()[r.camera_block].key.substr(7);
      for (int j = 0; j < r.num_residuals();) {
        const int o = r.observation_of[j];
        const PixelObservation& p = f.pixels[r.source[o]];
        PixelResidualOfFrame px;
        px.t = p.t;
        px.camera = camera;
        px.uv = p.uv;
        px.du = normalised[b][j] * r.sigma[j];
        px.dv = normalised[b][j + 1] * r.sigma[j + 1];
        px.sigma_px = p.sigma_px;
        j += 2;
        if (j < r.num_residuals() && r.observation_of[j] == o) {
          px.dr = normalised[b][j] * r.sigma[j];
          px.sigma_radius_px = r.sigma[j];
          ++j;
        }
        fr.frames.push_back(px);
      }
    }
    auto rms = [&](ResidualQuantity quantity) {
      const int q = static_cast<int>(quantity);
      return count[q] ? std::sqrt(sum[q] / count[q]) : 0.0;
    };
    auto n = [&](ResidualQuantity quantity) { return count[static_cast<int>(quantity)]; };
    fr.n_endpoints = n(ResidualQuantity::kEndpoint);
    fr.rms_endpoints = rms(ResidualQuantity::kEndpoint);
    fr.n_points = n(ResidualQuantity::kPoint) / 3;
    fr.rms_points_m = rms(ResidualQuantity::kPoint);
    fr.n_pixels = n(ResidualQuantity::kPixel) / 2;
    fr.rms_pixels = rms(ResidualQuantity::kPixel);
    fr.n_sizes = n(ResidualQuantity::kSize);
    fr.rms_size_px = rms(ResidualQuantity::kSize);
    fr.n_static = n(ResidualQuantity::kStatic);
    fr.rms_static = rms(ResidualQuantity::kStatic);
    const ParameterBlock& launch = problem.launch(static_cast<int>(k));
    if (f.spin_prior && launch.free[kSpinX] && launch.free[kSpinY] && launch.free[kSpinZ]) {
      const SpinPriorMisfit m = SpinMisfit(
          *f.spin_prior,
          Eigen::Vector3d(launch.value[kSpinX], launch.value[kSpinY], launch.value[kSpinZ]));
      fr.has_spin_prior = true;
      fr.spin_angle_deg = m.angle_deg;
      fr.spin_magnitude_ratio = m.magnitude_ratio;
    }
    out->flight_residuals.push_back(fr);
  }
  for (std::size_t b = 0; b < normalised.size(); ++b) {
    const ResidualBlock& r = problem.residual_blocks()[b];
    if (r.kind != ObservationKind::kSceneFact) continue;
    const ParameterBlock& cam = problem.blocks()[r.camera_block];
    const SceneFactObservation& fact = problem.files()[cam.file]->scene_facts[r.source[0]];
    SceneFactFitResidual sf;
    sf.key = fact.key;
    sf.kind = SceneFactKindName(fact.kind);
    sf.camera = cam.key.substr(7);
    const bool angle = fact.kind != SceneFactKind::kPlanePoints;
    sf.unit = angle ? "deg" : "m";
    // g is the sine of an angle for the line and the horizon.
    auto in_units = [&](double g) {
      return angle ? std::asin(std::clamp(g, -1.0, 1.0)) * 180.0 / std::numbers::pi : g;
    };
    for (int j = 0; j < r.num_residuals(); ++j) {
      sf.z.push_back(normalised[b][j]);
      sf.misfit.push_back(in_units(normalised[b][j] * r.sigma[j]));
      sf.sigma.push_back(in_units(r.sigma[j]));
    }
    out->scene_facts.push_back(sf);
  }
}

// Information criteria (Gaussian likelihood up to a constant), counting the
// determined parameters only.
void SetInformationCriteria(FitResult* out) {
  const int k = out->identifiable ? out->free_parameters : out->rank;
  out->dof = out->observations - k;
  out->chi2_reduced = out->dof > 0 ? out->chi2 / out->dof : std::nan("");
  out->aic = out->chi2 + 2.0 * k;
  out->bic = out->chi2 + k * std::log(std::max(out->observations, 1));
  if (out->dof <= 0) {
    out->warnings.push_back("no degrees of freedom left (" + std::to_string(out->observations) +
                            " observations, " + std::to_string(k) +
                            " determined parameters): the fit passes through the "
                            "data and its chi-square says nothing about the model");
  }
}

// Sigmas that hold when the misfit exceeds what the data's sigmas allow, and
// warnings where the formal numbers should not be read as they stand.
constexpr double kWarnChi2Reduced = 2.0;
// The sandwich or bootstrap sigma against sigma_scaled: a factor beyond
// which the report says so.
constexpr double kWarnSigmaRatio = 2.0;
constexpr double kWarnCorrelation = 0.99;
constexpr int kMaxCorrelationWarnings = 8;

void SetHonestSigmas(FitResult* out) {
  const double chi2r = out->chi2_reduced;
  out->sigma_scale = std::isfinite(chi2r) && chi2r > 1.0 ? std::sqrt(chi2r) : 1.0;
  for (FitParameter& p : out->parameters) p.sigma_scaled = p.sigma * out->sigma_scale;
  if (std::isfinite(chi2r) && chi2r > kWarnChi2Reduced) {
    out->warnings.push_back("reduced chi-square " + Fmt(chi2r, 3) +
                            ": the residuals are larger than the observations' sigmas say "
                            "(a model that does not describe the data, or sigmas too small); "
                            "the formal sigmas are too small, use the scaled ones (x " +
                            Fmt(out->sigma_scale, 3) +
                            "), or the flight-clustered (sandwich) ones where a warning below "
                            "says they are larger");
  }
  // Correlations near +-1: the data barely tell the two apart.
  // In the order of the pairs (a, b), a < b; only the entries computed
  // (a large problem's are O(N), not all N^2 pairs).
  std::vector<std::tuple<int, int, double>> pairs;
  out->correlation.ForEachStored([&](int a, int b, double r) {
    if (a != b && std::abs(r) > kWarnCorrelation) pairs.emplace_back(a, b, r);
  });
  std::sort(pairs.begin(), pairs.end());
  int shown = 0, more = 0;
  for (const auto& [a, b, r] : pairs) {
    if (shown++ >= kMaxCorrelationWarnings) {
      ++more;
      continue;
    }
    out->warnings.push_back(out->parameters[a].name + " and " + out->parameters[b].name +
                            " are correlated at " + Fmt(r, 4) +
                            ": the data barely tell them apart, and their sigmas are "
                            "large for that reason");
  }
  if (more) {
    out->warnings.push_back("and " + std::to_string(more) +
                            " more pairs with |correlation| > 0.99 (see covariance.correlation)");
  }
  // A sigma larger than the value: the data do not determine it. For
  // coefficients and the launch speed, against the value; for angles,
  // above 30 degrees (a heading of 0 has no scale of its own).
  for (const FitParameter& p : out->parameters) {
    const bool launch = !p.coefficient && !p.camera;
    const bool angle =
        (launch && (p.index == kPitch || p.index == kHeading || p.index == kAoa)) ||
        (p.camera && (p.index == kYaw || p.index == kCameraPitch || p.index == kRoll));
    const bool against_value =
        p.coefficient || (launch && p.index == kSpeed) || (p.camera && p.index == kFocal);
    const double s = p.sigma_scaled;
    if ((against_value && s > std::abs(p.value)) || (angle && s > 30.0)) {
      out->warnings.push_back(
          p.name + " = " + Fmt(p.value) + " +- " + Fmt(s, 3) + ": its sigma is larger than " +
          (angle ? std::string("30 degrees") : "its value") + ", so the data do not determine it");
    }
  }
  for (const ClassicalEstimate& c : out->classical) {
    if (c.cd_sigma * out->sigma_scale > std::abs(c.cd)) {
      out->warnings.push_back("classical CD of " + c.object + " = " + Fmt(c.cd) + " +- " +
                              Fmt(c.cd_sigma * out->sigma_scale, 3) +
                              ": not determined by the data");
    }
    if (!c.mass_known) {
      out->warnings.push_back(
          "the mass of " + c.object +
          " is not known: the flight determines cd / mass, not cd; the ballistic coefficient " +
          (std::isfinite(c.ballistic)
               ? "m / (CD A) = " + Fmt(c.ballistic) + " +- " +
                     Fmt(c.ballistic_sigma * out->sigma_scale, 3) + " kg/m^2"
               : std::string("m / (CD A) is unbounded (no drag seen), at least ") +
                     Fmt(c.ballistic_lower_95) + " kg/m^2 (95%)") +
          " is what it says (the cd shown assumes " + Fmt(c.mass) + " kg)");
    }
  }
}

// The coefficient blocks' values, sigmas and masks, and each flight's
// fitted scenario.
void SetEstimatesByBlock(const FitProblem& problem, FitResult* out) {
  for (int b = 0; b < problem.coefficient_block_count(); ++b) {
    const ParameterBlock& c = problem.blocks()[b];
    out->coefficients[c.key] = c.value;
    out->coefficient_free[c.key] = c.free;
    out->coefficient_families[c.key] = c.family;
    std::vector<std::string>& names = out->coefficient_names[c.key];
    for (int i = 0; i < c.size(); ++i) names.push_back(c.EntryName(i));
    for (const FitFlight& f : problem.flights()) {
      if (f.block == c.key) {
        out->coefficient_laws[c.key] = f.observations->scenario.coefficients.laws;
        break;
      }
    }
    out->coefficient_sigmas[c.key].assign(c.size(), 0.0);
  }
  for (const FitParameter& p : out->parameters) {
    if (p.coefficient) out->coefficient_sigmas[p.block][p.index] = p.sigma;
  }
  for (int b = problem.first_camera(); b < static_cast<int>(problem.blocks().size()); ++b) {
    // Named as in --free and the report's cameras.free ("side", or
    // "side@file1" when two files name a camera alike).
    CameraModel c = problem.FittedCamera(b);
    c.name = problem.blocks()[b].key.substr(7);
    out->fitted_cameras.push_back(c);
  }
  for (std::size_t k = 0; k < problem.flights().size(); ++k) {
    out->fitted_scenarios.push_back(problem.FittedScenario(static_cast<int>(k)));
    out->flight_names.push_back(problem.flights()[k].observations->name);
    out->flight_objects.push_back(problem.flights()[k].observations->object);
  }
}

// The sandwich's sigmas in report units: the formal sigma's unit scale
// (sigma / sqrt(C_ii)) applied to sqrt(V_ii).
// Takes the sandwich by value: its n x n matrix is moved into the result,
// not copied (7 GB at 30 000 parameters).
void SetSandwichSigmas(SandwichCovariance sandwich, FitResult* out) {
  out->sandwich_computed = sandwich.computed;
  out->sandwich_clusters = sandwich.clusters;
  out->sandwich_note = sandwich.reason;
  if (!sandwich.computed) return;
  for (std::size_t i = 0; i < out->parameters.size(); ++i) {
    FitParameter& p = out->parameters[i];
    const double c = out->covariance(i, i), v = sandwich.covariance(i, i);
    if (std::isfinite(v) && c > 0.0) p.sigma_sandwich = std::sqrt(v) * p.sigma / std::sqrt(c);
  }
  out->sandwich_covariance = std::move(sandwich.covariance);
}

void SetBootstrapSigmas(const BootstrapResult& b, FitResult* out) {
  out->bootstrap_replicates = b.replicates;
  out->bootstrap_failed = b.failed;
  for (FitParameter& p : out->parameters) {
    const auto it = b.sigma.find(p.name);
    if (it != b.sigma.end()) p.sigma_bootstrap = it->second;
  }
  if (b.failed > 0) {
    out->warnings.push_back("bootstrap: " + std::to_string(b.failed) + " of " +
                            std::to_string(b.replicates) +
                            " refits failed or did not converge and are left out");
  }
}

// The report says when the sigmas that do not trust the model disagree with
// the one it recommends (sigma_scaled) by more than a factor of 2.
void CompareSigmas(FitResult* out) {
  if (!out->sandwich_computed && !out->sandwich_note.empty() && out->free_parameters > 0 &&
      out->sandwich_clusters > 1) {
    out->notes.push_back("sandwich covariance not computed: " + out->sandwich_note);
  }
  for (const FitParameter& p : out->parameters) {
    for (const auto& [what, s] :
         {std::pair<const char*, double>{"flight-clustered (sandwich)", p.sigma_sandwich},
          {"bootstrap", p.sigma_bootstrap}}) {
      if (!std::isfinite(s) || !(p.sigma_scaled > 0.0)) continue;
      const double ratio = s / p.sigma_scaled;
      if (ratio > kWarnSigmaRatio) {
        out->warnings.push_back(
            p.name + ": the " + what + " sigma " + Fmt(s, 3) + " is " + Fmt(ratio, 3) +
            " times the scaled sigma " + Fmt(p.sigma_scaled, 3) +
            ": the flights differ from each other more than the model and their sigmas allow "
            "(a spread between flights, or a model that misses something flight by flight); "
            "quote the " +
            what + " sigma");
      } else if (ratio < 1.0 / kWarnSigmaRatio) {
        out->notes.push_back(p.name + ": the " + what + " sigma " + Fmt(s, 3) + " is " +
                             Fmt(ratio, 3) + " times the scaled sigma " + Fmt(p.sigma_scaled, 3) +
                             " (with few flights it is itself uncertain; the scaled sigma is "
                             "the cautious one)");
      }
    }
  }
}

// What the report should say about the data themselves.
std::vector<std::string> ObservationNotes(const std::vector<Observations>& observations) {
  std::vector<std::string> notes;
  for (const Observations& o : observations) {
    for (const std::string& nt : o.notes) notes.push_back(o.file + ": " + nt);
    for (const FlightObservations& f : o.flights) {
      for (const std::string& nt : f.notes) notes.push_back(nt);
      for (const EndpointObservation& e : f.endpoints) {
        const std::string q = EndpointQuantityName(e.quantity);
        if (e.from_interval) {
          notes.push_back(f.name + ": " + q + " interval [" + Fmt(e.low) + ", " + Fmt(e.high) +
                          "] fitted as its midpoint " + Fmt(e.value) +
                          " with sigma (b - a)/sqrt(12) = " + Fmt(e.sigma));
        }
        if (e.quantity == EndpointQuantity::kYAtPlane) {
          notes.push_back(f.name +
                          ": y_at_plane is y where the flight crosses its plane; a flight that "
                          "lands first gives y at the ground and its shortfall as a second "
                          "residual");
        }
      }
    }
  }
  return notes;
}

}  // namespace

FitResult FitObservations(const std::vector<Observations>& observations,
                          const FitSettings& settings) {
  const auto start_time = Clock::now();
  FitResult out;

  // 1. The problem, and what is free.
  FitProblem problem(observations, settings);
  out.magnus_law = problem.magnus_law();
  out.lift_sign = problem.LiftSignName();
  out.warnings = problem.warnings();
  out.parameters = problem.FreeParameters();
  out.free_parameters = static_cast<int>(out.parameters.size());
  out.observations = problem.ObservationCount();
  if (out.free_parameters == 0) {
    throw InputError("nothing to fit: no coefficient or launch quantity is free");
  }

  // 2. The solve, robustly reweighted if asked.
  BoundedSolver solver(&problem, settings);
  // A solve that ran out of iterations, counted when another goes on from
  // where it stopped (the last one's own status is `converged`).
  int capped = 0;
  auto count_capped = [&] { capped += solver.summary().termination_type == ceres::NO_CONVERGENCE; };
  const bool robust = settings.robust_loss != RobustLoss::kNone;
  for (int round = 0; round < (robust ? kMaxRobustRounds : 1); ++round) {
    if (round > 0) count_capped();
    solver.Solve();
    if (!robust || !solver.summary().IsSolutionUsable()) break;
    if (ReweightObservations(&problem, settings.robust_loss, settings.robust_scale) <
        kRobustWeightTolerance) {
      break;
    }
  }
  // 2b. The nuisance polish, if asked: each flight's nuisances refitted
  // alone from several starts, then the pooled solve again.
  if (settings.polish_nuisances && solver.summary().IsSolutionUsable()) {
    for (int round = 0; round < kMaxPolishRounds; ++round) {
      PolishRound r = PolishNuisances(&problem, settings, settings.threads);
      const bool gained = r.chi2_before - r.chi2_polished >= kPolishChi2Tolerance;
      if (r.moved > 0) {
        // Nuisances moved: the coefficients follow them (also after a
        // small gain, so that the solution is a stationary point again).
        count_capped();
        solver.Solve();
        if (!solver.summary().IsSolutionUsable()) break;
        r.chi2_solved = 2.0 * problem.Cost();
      }
      out.polish.push_back(r);
      if (!gained) break;
    }
  }
  out.iterations = solver.iterations();
  out.termination = solver.summary().message;
  out.converged = solver.converged();
  out.capped_solves = capped;
  if (out.converged && capped > 0) {
    // The polished SpinDOE spline fit (docs/REAL_DATA.md): its first solve
    // stopped at 200 iterations, and the polish went on to a minimum 800
    // in chi2 above the one a first solve of 600 iterations reaches.
    out.warnings.push_back(
        std::to_string(capped) + " solve(s) stopped at the iteration limit (" +
        std::to_string(settings.max_iterations) +
        ") and the fit went on from there (robust or polish rounds): it may have settled in a "
        "worse minimum than a longer solve reaches; rerun with a larger --max-iterations and "
        "compare the chi-square");
  }
  out.simulations = problem.counter().simulations.load();
  out.simulations_with_derivatives = problem.counter().with_derivatives.load();
  if (!solver.summary().IsSolutionUsable()) {
    // Nothing trustworthy to report: the caller exits 1 and writes nothing.
    out.converged = false;
    out.warnings.push_back("the solver failed: " + solver.summary().message +
                           " (a flight that never reaches its event, or a "
                           "point behind a camera, makes an evaluation fail)");
    out.seconds = SecondsSince(start_time);
    return out;
  }
  out.cost = solver.summary().final_cost;

  // 3. Chi-square (the data's own misfit, robust weights removed) and each
  // flight's residuals.
  const std::vector<std::vector<double>> normalised = problem.NormalisedResiduals();
  SetResiduals(problem, normalised, &out);
  SetStaticResiduals(problem, normalised, &out);
  out.downweighted = DownweightedObservations(problem);
  for (const std::string& w : solver.ReleaseHeld()) out.warnings.push_back(w);
  const std::vector<double*> blocks = problem.VariableBlocks();
  out.seconds_solve = SecondsSince(start_time);

  // 4. Identifiability.
  const auto identifiability_start = Clock::now();
  std::vector<std::string> names;
  for (const FitParameter& p : out.parameters) names.push_back(p.name);
  const Identifiability id = AnalyseIdentifiability(problem.problem(), blocks, names,
                                                    out.observations, problem.SharedBlocks());
  out.rank = id.rank;
  out.condition = id.condition;
  out.identifiable = id.identifiable;
  out.unidentifiable = id.unidentifiable;
  out.no_effect = id.no_effect;
  for (const std::string& w : id.warnings) out.warnings.push_back(w);
  out.seconds_identifiability = SecondsSince(identifiability_start);

  // 5. Covariance.
  const auto covariance_start = Clock::now();
  CovarianceReport cov = ComputeCovariance(problem.problem(), blocks, problem.SharedBlocks(),
                                           out.free_parameters, out.identifiable);
  for (const std::string& w : cov.warnings) out.warnings.push_back(w);
  out.covariance = std::move(cov.covariance);
  out.correlation = std::move(cov.correlation);
  out.seconds_covariance = SecondsSince(covariance_start);
  SetEstimates(problem, out.covariance, &out.parameters);
  out.classical = ClassicalEstimates(problem, out.parameters, out.covariance);
  SetSandwichSigmas(ComputeSandwichCovariance(problem, out.covariance, out.parameters), &out);

  // 6. Information criteria, honest sigmas, fitted scenarios, the report.
  SetInformationCriteria(&out);
  SetHonestSigmas(&out);
  SetEstimatesByBlock(problem, &out);
  if (settings.bootstrap > 0 && out.converged) {
    SetBootstrapSigmas(BootstrapOverFlights(observations, settings, out, settings.bootstrap,
                                            settings.bootstrap_seed),
                       &out);
  }
  out.notes = ObservationNotes(observations);
  CompareSigmas(&out);
  if (!out.converged) {
    out.warnings.push_back("the solver did not converge: " + solver.summary().message);
  }
  out.seconds = SecondsSince(start_time);
  out.report = FitReportJson(out, settings);
  return out;
}

}  // namespace aerofit
