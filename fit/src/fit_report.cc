#include "aerofit/fit/fit_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/classical_coefficients.h"
#include "aerofit/fit/fit_problem.h"
#include "aerofit/fit/free_parameters.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/nuisance_polish.h"
#include "report_format.h"

namespace aerofit {

using report::FiniteOrNull;
using report::Fmt;

namespace {

nlohmann::json CoefficientBlocksJson(const FitResult& r) {
  nlohmann::json blocks = nlohmann::json::object();
  for (const auto& [key, c] : r.coefficients) {
    const ElementFamily family = r.coefficient_families.at(key);
    const auto& free = r.coefficient_free.at(key);
    const std::vector<std::string>& names = r.coefficient_names.at(key);
    const auto laws = r.coefficient_laws.find(key);
    const bool with_laws = laws != r.coefficient_laws.end() && laws->second.active;
    nlohmann::json b;
    for (int i = 0; i < static_cast<int>(c.size()); ++i) {
      if (family == ElementFamily::kSurface && names[i] == "cl") continue;
      if (names[i].rfind("unused", 0) == 0) continue;
      nlohmann::json v = {{"value", c[i]}, {"free", free[i]}};
      const bool bounded = !with_laws || laws->second.ParameterBoundedAtZero(i);
      if (free[i] && bounded && c[i] <= 1e-12) v["at_bound"] = true;
      if (free[i]) {
        const double sigma = r.coefficient_sigmas.at(key)[i];
        v["sigma"] = FiniteOrNull(sigma);
        v["sigma_scaled"] = FiniteOrNull(sigma * r.sigma_scale);
        for (const FitParameter& p : r.parameters) {
          if (!p.coefficient || p.block != key || p.index != i) continue;
          if (std::isfinite(p.sigma_sandwich)) v["sigma_sandwich"] = p.sigma_sandwich;
          if (std::isfinite(p.sigma_bootstrap)) v["sigma_bootstrap"] = p.sigma_bootstrap;
        }
      }
      b[names[i]] = v;
    }
    b["family"] = FamilyName(family);
    if (with_laws) b["laws"] = LawShapesJson(laws->second);
    blocks[key] = b;
  }
  return blocks;
}

nlohmann::json ClassicalJson(const FitResult& r) {
  nlohmann::json classical = nlohmann::json::object();
  for (const ClassicalEstimate& c : r.classical) {
    nlohmann::json j = {{"cd", c.cd},
                        {"cd_sigma", FiniteOrNull(c.cd_sigma)},
                        {"cl", c.cl},
                        {"cl_sigma", FiniteOrNull(c.cl_sigma)},
                        {"reference_area", c.reference_area},
                        {"at", "launch of " + c.flight + ", |V| = " + Fmt(c.speed) + " m/s"},
                        {"mass_known", c.mass_known},
                        {"ballistic_coefficient", FiniteOrNull(c.ballistic)},
                        {"ballistic_coefficient_sigma", FiniteOrNull(c.ballistic_sigma)},
                        {"ballistic_coefficient_lower_95", FiniteOrNull(c.ballistic_lower_95)}};
    if (r.sigma_scale > 1.0) {
      j["cd_sigma_scaled"] = FiniteOrNull(c.cd_sigma * r.sigma_scale);
      j["cl_sigma_scaled"] = FiniteOrNull(c.cl_sigma * r.sigma_scale);
    }
    classical[c.object] = j;
  }
  return classical;
}

nlohmann::json CovarianceJson(const FitResult& r) {
  const int n = static_cast<int>(r.parameters.size());
  nlohmann::json names = nlohmann::json::array(), cov = nlohmann::json::array(),
                 cor = nlohmann::json::array();
  // A large problem's matrix would be mostly launch nuisances (a million
  // entries for 200 flights): the report keeps the coefficients' part; each
  // nuisance keeps its sigma.
  std::vector<int> shown;
  for (int a = 0; a < n; ++a) {
    if (n <= kLargeProblem || r.parameters[a].coefficient) shown.push_back(a);
  }
  for (int a : shown) {
    names.push_back(r.parameters[a].name);
    nlohmann::json row = nlohmann::json::array(), crow = nlohmann::json::array();
    for (int b : shown) {
      row.push_back(FiniteOrNull(r.covariance(a, b)));
      crow.push_back(FiniteOrNull(r.correlation(a, b)));
    }
    cov.push_back(row);
    cor.push_back(crow);
  }
  return {{"parameters", names},
          {"matrix", cov},
          {"correlation", cor},
          {"rank", r.rank},
          {"condition", FiniteOrNull(r.condition)},
          {"identifiable", r.identifiable},
          {"scope", static_cast<int>(shown.size()) == n
                        ? "all free parameters"
                        : "coefficients only (the nuisances' sigmas are under nuisance)"},
          {"units",
           "block units: coefficients, m/s, rad, m, rad/s, s, m/s^2, kg/m^3; cameras px, m, rad"}};
}

nlohmann::json ResidualsJson(const FitResult& r) {
  nlohmann::json residuals = {{"chi2", r.chi2}, {"flights", nlohmann::json::object()}};
  for (const FlightFitResiduals& fr : r.flight_residuals) {
    nlohmann::json f = {{"chi2", fr.chi2}};
    if (fr.n_endpoints) f["endpoints"] = {{"n", fr.n_endpoints}, {"rms", fr.rms_endpoints}};
    if (fr.n_points) f["points"] = {{"n", fr.n_points}, {"rms_m", fr.rms_points_m}};
    if (fr.n_pixels) f["pixels"] = {{"n", fr.n_pixels}, {"rms_px", fr.rms_pixels}};
    if (fr.n_sizes) f["sizes"] = {{"n", fr.n_sizes}, {"rms_px", fr.rms_size_px}};
    if (fr.n_static) f["static"] = {{"n", fr.n_static}, {"rms", fr.rms_static}};
    if (fr.has_spin_prior) {
      f["spin_prior"] = {{"angle_deg", fr.spin_angle_deg},
                         {"magnitude_ratio", fr.spin_magnitude_ratio}};
    }
    if (!fr.frames.empty()) {
      // Model minus measurement, per frame (what `fit --plot` draws).
      nlohmann::json frames = nlohmann::json::array();
      for (const PixelResidualOfFrame& px : fr.frames) {
        nlohmann::json one = {{"t", px.t},   {"camera", px.camera}, {"uv", {px.uv[0], px.uv[1]}},
                              {"du", px.du}, {"dv", px.dv},         {"sigma_px", px.sigma_px}};
        if (std::isfinite(px.dr)) {
          one["dr"] = px.dr;
          one["sigma_radius_px"] = px.sigma_radius_px;
        }
        frames.push_back(one);
      }
      f["frames"] = frames;
    }
    residuals["flights"][fr.name] = f;
  }
  if (!r.scene_facts.empty()) {
    nlohmann::json facts = nlohmann::json::array();
    for (const SceneFactFitResidual& sf : r.scene_facts) {
      facts.push_back({{"key", sf.key},
                       {"kind", sf.kind},
                       {"camera", sf.camera},
                       {"misfit", sf.misfit},
                       {"sigma", sf.sigma},
                       {"unit", sf.unit},
                       {"z", sf.z}});
    }
    residuals["scene_facts"] = facts;
  }
  if (!r.static_rows.empty()) {
    // The element model beside each wind-tunnel row.
    nlohmann::json rows = nlohmann::json::array();
    for (const StaticFitResidual& s : r.static_rows) {
      nlohmann::json one = {{"flight", s.flight},
                            {"key", s.key},
                            {"quantity", s.quantity},
                            {"variable", s.variable},
                            {"x", s.x},
                            {"alpha_deg", s.alpha_deg},
                            {"speed", s.speed},
                            {"spin", s.spin},
                            {"reynolds", s.reynolds},
                            {"spin_ratio", s.spin_ratio},
                            {"value", s.value},
                            {"sigma", s.sigma},
                            {"model", s.model},
                            {"residual", s.model - s.value},
                            {"z", s.z},
                            {"moved_by_coefficients", s.moved}};
      if (!s.table.empty()) one["table"] = s.table;
      rows.push_back(one);
    }
    residuals["static"] = rows;
  }
  return residuals;
}

nlohmann::json StaticCurvesJson(const FitResult& r) {
  nlohmann::json curves = nlohmann::json::array();
  for (const StaticCurveFit& c : r.static_curves) {
    curves.push_back({{"flight", c.flight},
                      {"table", c.table.empty() ? nlohmann::json() : nlohmann::json(c.table)},
                      {"quantity", c.quantity},
                      {"variable", c.variable},
                      {"rows", c.rows},
                      {"chi2", c.chi2},
                      {"rms", c.rms},
                      {"out_of_reach", c.out_of_reach},
                      {"beyond_3_sigma", c.beyond_3_sigma},
                      {"findings", c.findings}});
  }
  return curves;
}

// The nuisance polish's rounds (nuisance_polish.h).
nlohmann::json PolishJson(const FitResult& r) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const PolishRound& p : r.polish) {
    nlohmann::json from = nlohmann::json::object();
    for (int s = 0; s < kPolishStartCount; ++s) {
      from[PolishStartName(static_cast<PolishStart>(s))] = p.moved_from[s];
    }
    rounds.push_back({{"chi2_before", p.chi2_before},
                      {"chi2_polished", p.chi2_polished},
                      {"chi2_solved", p.chi2_solved},
                      {"flights", p.flights},
                      {"moved", p.moved},
                      {"moved_from", from},
                      {"failed", p.failed},
                      {"simulations", p.simulations}});
  }
  return {{"rounds", rounds}};
}

}  // namespace

nlohmann::json FitReportJson(const FitResult& r, const FitSettings& settings) {
  nlohmann::json j;
  j["format"] = "aerofit.fit/1";
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["cost"] = r.cost;
  j["iterations"] = r.iterations;
  j["simulations"] = r.simulations;
  j["seconds"] = r.seconds;
  j["seconds_by_phase"] = {{"solve", r.seconds_solve},
                           {"identifiability", r.seconds_identifiability},
                           {"covariance", r.seconds_covariance}};
  j["differentiation"] = DifferentiationName(settings.differentiation);
  j[settings.sharing == CoefficientSharing::kFamily ? "families" : "objects"] =
      CoefficientBlocksJson(r);
  j["classical"] = ClassicalJson(r);
  j["model"] = {{"magnus_law", MagnusLawName(r.magnus_law)},
                {"lift_sign", r.lift_sign},
                {"aic", r.aic},
                {"bic", r.bic},
                {"chi2", r.chi2},
                {"chi2_reduced", FiniteOrNull(r.chi2_reduced)},
                {"sigma_scale", r.sigma_scale},
                {"dof", r.dof},
                {"observations", r.observations},
                {"free_parameters", r.free_parameters},
                {"sharing", settings.sharing == CoefficientSharing::kFamily ? "family" : "object"},
                {"sandwich",
                 {{"computed", r.sandwich_computed},
                  {"clusters", r.sandwich_clusters},
                  {"note", r.sandwich_note}}},
                {"bootstrap",
                 {{"replicates", r.bootstrap_replicates},
                  {"failed", r.bootstrap_failed},
                  {"seed", settings.bootstrap_seed}}}};
  if (settings.polish_nuisances) j["polish"] = PolishJson(r);
  j["covariance"] = CovarianceJson(r);
  if (!r.identifiable) j["unidentifiable"] = r.unidentifiable;
  nlohmann::json nuisance = nlohmann::json::object();
  nlohmann::json cameras = nlohmann::json::object();
  for (const FitParameter& p : r.parameters) {
    if (p.coefficient) continue;
    nlohmann::json v = {{"value", p.value}, {"sigma", FiniteOrNull(p.sigma)}};
    v["sigma_scaled"] = FiniteOrNull(p.sigma_scaled);
    if (std::isfinite(p.sigma_sandwich)) v["sigma_sandwich"] = p.sigma_sandwich;
    if (std::isfinite(p.sigma_bootstrap)) v["sigma_bootstrap"] = p.sigma_bootstrap;
    if (p.camera) {
      cameras[p.block.substr(7)][CameraIndexName(p.index)] = v;
    } else {
      nuisance[p.block][LaunchIndexName(p.index)] = v;
    }
  }
  j["nuisance"] = nuisance;
  // Every camera of the fit as an aerofit.camera/1 object, fitted or not,
  // with its free quantities above.
  nlohmann::json fitted = nlohmann::json::object();
  for (const CameraModel& c : r.fitted_cameras) fitted[c.name] = CameraJson(c);
  j["cameras"] = {{"free", cameras}, {"fitted", fitted}};
  j["residuals"] = ResidualsJson(r);
  if (!r.static_curves.empty()) j["static_curves"] = StaticCurvesJson(r);
  j["robust_loss"] = {{"loss", RobustLossName(settings.robust_loss)},
                      {"scale_sigma", settings.robust_scale},
                      {"downweighted", r.downweighted}};
  j["warnings"] = r.warnings;
  j["notes"] = r.notes;
  return j;
}

std::string FitSummary(const FitResult& r) {
  std::ostringstream s;
  std::vector<std::string> names;
  for (const FitParameter& p : r.parameters) names.push_back(p.name);
  s << "fit: " << DescribeFreeParameters(names, static_cast<int>(r.flight_names.size())) << "\n";
  s << "fit: " << (r.converged ? "converged" : "DID NOT CONVERGE") << " in " << r.iterations
    << " iterations, " << r.simulations << " simulations, " << Fmt(r.seconds, 3)
    << " s; magnus law " << MagnusLawName(r.magnus_law) << "\n";
  if (!r.polish.empty()) {
    int moved = 0;
    for (const PolishRound& p : r.polish) moved += p.moved;
    const PolishRound &first = r.polish.front(), &last = r.polish.back();
    s << "fit: nuisance polish, " << r.polish.size() << " round(s): chi2 " << Fmt(first.chi2_before)
      << " -> " << Fmt(last.chi2_solved) << ", " << moved << " flight nuisance set(s) replaced";
    int from[kPolishStartCount] = {};
    for (const PolishRound& p : r.polish) {
      for (int k = 0; k < kPolishStartCount; ++k) from[k] += p.moved_from[k];
    }
    if (moved > 0) {
      s << " (";
      for (int k = 0; k < kPolishStartCount; ++k) {
        s << (k ? ", " : "") << from[k] << " from the "
          << PolishStartName(static_cast<PolishStart>(k)) << " start";
      }
      s << ")";
    }
    s << "\n";
  }
  const bool scaled = r.sigma_scale > 1.0;
  const bool sandwich = r.sandwich_computed;
  const bool bootstrap = r.bootstrap_replicates > 0;
  s << "  parameter                 value        sigma"
    << (scaled ? "        sigma x sqrt(chi2_red)" : "") << (sandwich ? " sandwich    " : "")
    << (bootstrap ? " bootstrap" : "") << "\n";
  const bool many = r.parameters.size() > 40;
  int hidden = 0;
  for (const FitParameter& p : r.parameters) {
    if (many && !p.coefficient) {
      ++hidden;
      continue;
    }
    char b[160];
    std::snprintf(b, sizeof b, "  %-24s %-12.6g %-12.4g", p.name.c_str(), p.value, p.sigma);
    s << b;
    if (scaled) {
      std::snprintf(b, sizeof b, " %-12.4g", p.sigma_scaled);
      s << b;
    }
    if (sandwich) {
      std::snprintf(b, sizeof b, " %-12.4g", p.sigma_sandwich);
      s << b;
    }
    if (bootstrap) {
      std::snprintf(b, sizeof b, " %-12.4g", p.sigma_bootstrap);
      s << b;
    }
    s << "\n";
  }
  if (hidden) s << "  (" << hidden << " launch nuisances: see the report's nuisance)\n";
  char b[200];
  std::snprintf(b, sizeof b,
                "  chi2 %.4g, %d observations, %d free, reduced chi2 %.4g, AIC "
                "%.4g, BIC %.4g, rank %d, condition %.3g\n",
                r.chi2, r.observations, r.free_parameters, r.chi2_reduced, r.aic, r.bic, r.rank,
                r.condition);
  s << b;
  if (r.flight_residuals.size() > 20) {
    // Many flights: the spread of the per-flight point RMS, not every line.
    std::vector<double> rms;
    for (const FlightFitResiduals& f : r.flight_residuals) {
      if (f.n_points) rms.push_back(f.rms_points_m);
    }
    std::sort(rms.begin(), rms.end());
    s << "  " << r.flight_residuals.size() << " flights";
    if (!rms.empty()) {
      s << "; points rms per flight: median " << Fmt(rms[rms.size() / 2]) << " m, 90% "
        << Fmt(rms[rms.size() * 9 / 10]) << " m, max " << Fmt(rms.back()) << " m";
    }
    s << " (each flight in the report's residuals)\n";
    std::vector<double> angle, ratio;
    for (const FlightFitResiduals& f : r.flight_residuals) {
      if (f.has_spin_prior && std::isfinite(f.spin_angle_deg) &&
          std::isfinite(f.spin_magnitude_ratio)) {
        angle.push_back(f.spin_angle_deg);
        ratio.push_back(f.spin_magnitude_ratio);
      }
    }
    std::sort(angle.begin(), angle.end());
    std::sort(ratio.begin(), ratio.end());
    if (!angle.empty()) {
      const std::size_t n = angle.size();
      s << "  spin axis from the measured one (spin_prior), " << n << " flights: median "
        << Fmt(angle[n / 2], 3) << " deg, 90% " << Fmt(angle[n * 9 / 10], 3) << " deg, max "
        << Fmt(angle.back(), 3) << " deg; |w|/|w_m| median " << Fmt(ratio[n / 2], 4)
        << ", 10% to 90% " << Fmt(ratio[n / 10], 4) << " to " << Fmt(ratio[n * 9 / 10], 4) << "\n";
    }
  }
  for (const FlightFitResiduals& f : r.flight_residuals) {
    if (r.flight_residuals.size() > 20) break;
    s << "  " << f.name << ":";
    if (f.n_endpoints) s << " endpoints rms " << Fmt(f.rms_endpoints);
    if (f.n_points) s << " points rms " << Fmt(f.rms_points_m) << " m";
    if (f.n_pixels) s << " pixels rms " << Fmt(f.rms_pixels) << " px";
    if (f.n_sizes) s << ", apparent size rms " << Fmt(f.rms_size_px) << " px";
    if (f.n_static) s << " static rows rms " << Fmt(f.rms_static, 3);
    if (f.has_spin_prior) {
      s << "; spin " << Fmt(f.spin_angle_deg, 3) << " deg from the measured axis, |w|/|w_m| "
        << Fmt(f.spin_magnitude_ratio, 3);
    }
    s << "\n";
  }
  // Spins free within their priors have more than one minimum of their
  // axis, and the pooled solve keeps the one its path found
  // (nuisance_polish.h); say so when the polish was not run.
  const auto spins_free =
      std::count_if(r.flight_residuals.begin(), r.flight_residuals.end(),
                    [](const FlightFitResiduals& f) { return f.has_spin_prior; });
  if (spins_free > 0 && r.polish.empty()) {
    s << "  note: " << spins_free
      << " flight(s) have the spin free within a spin_prior and were not polished: the solve "
         "can stop in a local minimum of a spin axis; --polish refits each flight's launch from "
         "several starts\n";
  }
  for (const StaticCurveFit& c : r.static_curves) {
    for (const std::string& line : c.findings) s << "  static " << c.flight << ": " << line << "\n";
  }
  for (const SceneFactFitResidual& sf : r.scene_facts) {
    s << "  " << sf.kind << " (" << sf.key << ", camera " << sf.camera << "): misfit";
    for (std::size_t i = 0; i < sf.misfit.size(); ++i) {
      s << (i ? ", " : " ") << Fmt(sf.misfit[i], 3) << " " << sf.unit << " (" << Fmt(sf.z[i], 2)
        << " sigma)";
    }
    s << "\n";
  }
  for (const ClassicalEstimate& c : r.classical) {
    s << "  classical " << c.object << ": CD " << Fmt(c.cd) << " +- "
      << Fmt(c.cd_sigma * r.sigma_scale, 3) << ", CL " << Fmt(c.cl) << " +- "
      << Fmt(c.cl_sigma * r.sigma_scale, 3) << " (at the launch of " << c.flight << ")\n";
  }
  if (!r.identifiable) {
    s << "  NOT IDENTIFIABLE:\n";
    for (const std::string& u : r.unidentifiable) s << "    " << u << "\n";
  }
  for (const std::string& w : r.warnings) s << "  warning: " << w << "\n";
  for (const std::string& d : r.downweighted) s << "  down-weighted: " << d << "\n";
  return s.str();
}

}  // namespace aerofit
