#include "aerofit/fit/per_flight.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>

#include "aerofit/core/air.h"
#include "aerofit/core/error.h"
#include "aerofit/core/launch.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/parameter_block.h"
#include "parallel.h"
#include "report_format.h"

namespace aerofit {

using report::FiniteOrNull;
using report::Fmt;

namespace {

// What one flight's own fit says.
FlightFit Row(const FlightObservations& f, const FitResult& r) {
  FlightFit row;
  row.name = f.name;
  row.object = f.object;
  row.converged = r.converged;
  row.identifiable = r.identifiable;
  row.termination = r.termination;
  row.chi2 = r.chi2;
  row.dof = r.dof;
  row.chi2_reduced = r.chi2_reduced;
  row.warnings = r.warnings;
  if (!r.flight_residuals.empty() && r.flight_residuals.front().has_spin_prior) {
    row.has_spin_prior = true;
    row.spin_angle_deg = r.flight_residuals.front().spin_angle_deg;
    row.spin_magnitude_ratio = r.flight_residuals.front().spin_magnitude_ratio;
  }
  if (!r.coefficients.empty()) {
    const auto& [key, c] = *r.coefficients.begin();
    const ElementFamily family = r.coefficient_families.at(key);
    row.family = FamilyName(family);
    row.value = c;
    row.free = r.coefficient_free.at(key);
    row.sigma = r.coefficient_sigmas.at(key);
    row.sigma_scaled.resize(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      row.names.push_back(r.coefficient_names.at(key)[i]);
      if (!row.free[i]) row.sigma[i] = std::nan("");
      row.sigma_scaled[i] = row.sigma[i] * r.sigma_scale;
    }
  }
  if (!r.classical.empty()) {
    const ClassicalEstimate& c = r.classical.front();
    row.has_classical = true;
    row.CD = c.cd;
    row.CD_sigma = c.cd_sigma * r.sigma_scale;
    row.CL = c.cl;
    row.CL_sigma = c.cl_sigma * r.sigma_scale;
    row.speed = c.speed;
    // The flow at launch: Re = rho V L / mu (L = 2 sqrt(A_ref / pi)) and
    // S = r_M |w x V^| / V, from the fitted scenario.
    const Scenario& s = r.fitted_scenarios.front();
    const double length = 2.0 * std::sqrt(c.reference_area / std::numbers::pi);
    const double mu = AirViscosity(s.air_temperature_c.value_or(kIsaSeaLevelTemperatureC));
    row.reynolds = s.air.rho * c.speed * length / mu;
    const RigidBodyState<double> s0 = InitialState(s.launch);
    const double v = s0.v_W.norm();
    if (v > 0.0) {
      const Vec3<double> w_W = s0.R_WB() * s0.w_B;
      row.spin_ratio = s.body.mesh.magnus_radius * w_W.cross(s0.v_W / v).norm() / v;
    }
  }
  return row;
}

FlightSpread SpreadOf(const std::string& name, const std::vector<double>& values,
                      const std::vector<double>& sigmas) {
  FlightSpread s;
  s.coefficient = name;
  s.flights = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0.0, sum_s2 = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sum += values[i];
    sum_s2 += sigmas[i] * sigmas[i];
  }
  s.mean = sum / values.size();
  double var = 0.0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.sd = values.size() > 1 ? std::sqrt(var / (values.size() - 1)) : std::nan("");
  auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  };
  s.median = median(values);
  s.median_sigma = median(sigmas);
  s.excess = s.sd / std::sqrt(sum_s2 / values.size());
  return s;
}

// The coefficient names of the table in the order first seen: cd, cl, cm
// for element bodies, then a lumped_disc's.
std::vector<std::string> ColumnNames(const std::vector<FlightFit>& rows) {
  std::vector<std::string> names;
  for (const FlightFit& r : rows) {
    for (const std::string& n : r.names) {
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
  }
  if (names.empty()) names = {"cd", "cl", "cm"};
  return names;
}

int IndexOf(const FlightFit& r, const std::string& name) {
  const auto it = std::find(r.names.begin(), r.names.end(), name);
  return it == r.names.end() ? -1 : static_cast<int>(it - r.names.begin());
}

std::vector<FlightSpread> Spreads(const std::vector<FlightFit>& rows) {
  std::vector<FlightSpread> out;
  for (const std::string& name : ColumnNames(rows)) {
    std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> by_family;
    for (const FlightFit& r : rows) {
      const int i = IndexOf(r, name);
      if (i < 0 || !r.converged || !r.identifiable || !r.free[i] ||
          !std::isfinite(r.sigma_scaled[i])) {
        continue;
      }
      by_family[r.family].first.push_back(r.value[i]);
      by_family[r.family].second.push_back(r.sigma_scaled[i]);
    }
    for (const auto& [family, vs] : by_family) {
      out.push_back(SpreadOf(family + "." + name, vs.first, vs.second));
    }
  }
  for (const char* q : {"CD", "CL"}) {
    std::vector<double> v, s;
    for (const FlightFit& r : rows) {
      const double x = q[1] == 'D' ? r.CD : r.CL, sx = q[1] == 'D' ? r.CD_sigma : r.CL_sigma;
      if (r.converged && r.identifiable && r.has_classical && std::isfinite(sx) && sx > 0) {
        v.push_back(x);
        s.push_back(sx);
      }
    }
    if (!v.empty()) out.push_back(SpreadOf(q, v, s));
  }
  return out;
}

nlohmann::json Report(const PerFlightResult& r, const FitSettings& settings) {
  nlohmann::json flights = nlohmann::json::array();
  for (const FlightFit& f : r.flights) {
    nlohmann::json j = {{"name", f.name},
                        {"object", f.object},
                        {"family", f.family},
                        {"converged", f.converged},
                        {"identifiable", f.identifiable},
                        {"termination", f.termination},
                        {"chi2", FiniteOrNull(f.chi2)},
                        {"dof", f.dof},
                        {"chi2_reduced", FiniteOrNull(f.chi2_reduced)},
                        {"warnings", f.warnings}};
    for (std::size_t i = 0; i < f.names.size(); ++i) {
      if (f.family == "surface" && i == 1) continue;
      j[f.names[i]] = {{"value", f.value[i]},
                       {"free", static_cast<bool>(f.free[i])},
                       {"sigma", FiniteOrNull(f.sigma[i])},
                       {"sigma_scaled", FiniteOrNull(f.sigma_scaled[i])}};
    }
    if (f.has_classical) {
      j["classical"] = {{"CD", f.CD},
                        {"CD_sigma_scaled", FiniteOrNull(f.CD_sigma)},
                        {"CL", f.CL},
                        {"CL_sigma_scaled", FiniteOrNull(f.CL_sigma)},
                        {"speed", f.speed},
                        {"reynolds", f.reynolds},
                        {"spin_ratio", f.spin_ratio}};
    }
    if (f.has_spin_prior) {
      j["spin_prior"] = {{"angle_deg", f.spin_angle_deg},
                         {"magnitude_ratio", f.spin_magnitude_ratio}};
    }
    flights.push_back(j);
  }
  nlohmann::json spread = nlohmann::json::array();
  for (const FlightSpread& s : r.spread) {
    spread.push_back({{"coefficient", s.coefficient},
                      {"flights", s.flights},
                      {"mean", s.mean},
                      {"sd", FiniteOrNull(s.sd)},
                      {"median", s.median},
                      {"median_sigma", s.median_sigma},
                      {"excess", FiniteOrNull(s.excess)}});
  }
  return {{"format", "aerofit.per_flight/1"},
          {"free", settings.free},
          {"flights", flights},
          {"spread", spread}};
}

std::string Csv(const std::vector<FlightFit>& rows) {
  std::ostringstream s;
  // One value and sigma column per coefficient name (cd, cl, cm; a
  // lumped_disc's ten), empty where a flight's block has no such entry.
  const std::vector<std::string> names = ColumnNames(rows);
  s << "name,object,family,converged,identifiable";
  for (const std::string& n : names) s << "," << n << "," << n << "_sigma_scaled";
  s << ",CD,CD_sigma_scaled,CL,CL_sigma_scaled,speed,Re,S,chi2,dof,chi2_reduced\n";
  auto num = [](double v) { return std::isfinite(v) ? Fmt(v, 8) : std::string(); };
  for (const FlightFit& f : rows) {
    s << f.name << "," << f.object << "," << f.family << "," << f.converged << ","
      << f.identifiable;
    for (const std::string& n : names) {
      const int i = IndexOf(f, n);
      if (i < 0) {
        s << ",,";
      } else {
        s << "," << num(f.value[i]) << "," << num(f.sigma_scaled[i]);
      }
    }
    if (f.has_classical) {
      s << "," << num(f.CD) << "," << num(f.CD_sigma) << "," << num(f.CL) << "," << num(f.CL_sigma)
        << "," << num(f.speed) << "," << num(f.reynolds) << "," << num(f.spin_ratio);
    } else {
      s << ",,,,,,,";
    }
    s << "," << num(f.chi2) << "," << f.dof << "," << num(f.chi2_reduced) << "\n";
  }
  return s.str();
}

std::string Summary(const PerFlightResult& r) {
  std::ostringstream s;
  int converged = 0;
  for (const FlightFit& f : r.flights) converged += f.converged;
  s << "fit --per-flight: " << r.flights.size() << " flights, " << converged << " converged\n";
  if (r.flights.size() <= 20) {
    for (const FlightFit& f : r.flights) {
      s << "  " << f.name << ":";
      if (!f.converged) {
        s << " not converged (" << f.termination << ")\n";
        continue;
      }
      for (std::size_t i = 0; i < f.names.size(); ++i) {
        if (f.free[i]) {
          s << " " << f.names[i] << " " << Fmt(f.value[i]) << " +- " << Fmt(f.sigma_scaled[i], 3);
        }
      }
      if (f.has_classical) {
        s << "; CD " << Fmt(f.CD) << " +- " << Fmt(f.CD_sigma, 3) << ", Re " << Fmt(f.reynolds, 3)
          << ", S " << Fmt(f.spin_ratio, 3);
      }
      if (f.has_spin_prior) {
        s << "; spin " << Fmt(f.spin_angle_deg, 3) << " deg from measured, |w|/|w_m| "
          << Fmt(f.spin_magnitude_ratio, 3);
      }
      s << "; chi2_red " << Fmt(f.chi2_reduced, 3) << (f.identifiable ? "" : " NOT IDENTIFIABLE")
        << "\n";
    }
  }
  // The measured spins' misfits over the converged flights with a spin_prior.
  std::vector<double> angle, ratio;
  for (const FlightFit& f : r.flights) {
    if (f.converged && f.has_spin_prior && std::isfinite(f.spin_angle_deg) &&
        std::isfinite(f.spin_magnitude_ratio)) {
      angle.push_back(f.spin_angle_deg);
      ratio.push_back(f.spin_magnitude_ratio);
    }
  }
  if (!angle.empty()) {
    std::sort(angle.begin(), angle.end());
    std::sort(ratio.begin(), ratio.end());
    const std::size_t n = angle.size();
    s << "  spin axis from the measured one (spin_prior), " << n << " flights: median "
      << Fmt(angle[n / 2], 3) << " deg, 90% " << Fmt(angle[n * 9 / 10], 3) << " deg; |w|/|w_m| "
      << "median " << Fmt(ratio[n / 2], 4) << ", 10% to 90% " << Fmt(ratio[n / 10], 4) << " to "
      << Fmt(ratio[n * 9 / 10], 4) << "\n";
  }
  for (const FlightSpread& p : r.spread) {
    s << "  " << p.coefficient << " over " << p.flights << " flights: mean " << Fmt(p.mean)
      << ", sd " << Fmt(p.sd, 3) << ", median " << Fmt(p.median) << ", median sigma "
      << Fmt(p.median_sigma, 3);
    if (std::isfinite(p.excess)) {
      s << "; the flights scatter " << Fmt(p.excess, 3) << " times their own sigmas"
        << (p.excess > 2.0 ? " (they differ: a pooled fit's formal sigma is too small)" : "");
    }
    s << "\n";
  }
  return s.str();
}

}  // namespace

PerFlightResult FitEachFlight(const std::vector<Observations>& observations,
                              const FitSettings& settings, int threads) {
  std::vector<std::pair<int, int>> index;
  for (std::size_t f = 0; f < observations.size(); ++f) {
    for (std::size_t i = 0; i < observations[f].flights.size(); ++i) {
      index.emplace_back(static_cast<int>(f), static_cast<int>(i));
    }
  }
  if (index.empty()) throw InputError("no flights to fit");
  FitSettings one = settings;
  one.sharing = CoefficientSharing::kObject;
  one.bootstrap = 0;
  one.verbose = false;
  one.threads = 1;  // the flights run in parallel, each on one thread
  PerFlightResult out;
  out.flights.resize(index.size());
  std::vector<std::string> input_errors(index.size());
  ParallelFor(static_cast<int>(index.size()), threads > 0 ? threads : DefaultThreads(), [&](int k) {
    const auto [f, i] = index[k];
    Observations alone = observations[f];
    alone.flights = {observations[f].flights[i]};
    const FlightObservations& flight = alone.flights.front();
    try {
      out.flights[k] = Row(flight, FitObservations({alone}, one));
    } catch (const InputError& e) {
      input_errors[k] = e.what();
      out.flights[k].name = flight.name;
      out.flights[k].object = flight.object;
      out.flights[k].termination = e.what();
    }
  });
  const bool all_failed = std::all_of(input_errors.begin(), input_errors.end(),
                                      [](const std::string& e) { return !e.empty(); });
  if (all_failed) throw InputError(input_errors.front());
  out.spread = Spreads(out.flights);
  out.report = Report(out, settings);
  out.csv = Csv(out.flights);
  out.summary = Summary(out);
  return out;
}

}  // namespace aerofit
