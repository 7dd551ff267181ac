#include "aerofit/fit/plan.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/covariance_report.h"
#include "aerofit/fit/fit_problem.h"
#include "aerofit/fit/free_parameters.h"
#include "aerofit/fit/identifiability.h"
#include "report_format.h"

namespace aerofit {

using report::FiniteOrNull;
using report::Fmt;

namespace {

using Clock = std::chrono::steady_clock;

bool Shared(const FitParameter& p) { return p.coefficient || p.camera; }

double ReportScale(const FitParameter& p) {
  return p.camera ? CameraReportScale(p.index) : 1.0;  // shared: coefficients or cameras
}

// The inverse of a symmetric positive definite information matrix, on its
// unit-diagonal form (the units of focal lengths and coefficients differ by
// orders of magnitude); false when singular.
bool InvertInformation(const Eigen::MatrixXd& I, Eigen::MatrixXd* out) {
  const int n = static_cast<int>(I.rows());
  if (n == 0) {
    *out = I;
    return true;
  }
  const Eigen::VectorXd d = I.diagonal().cwiseMax(0.0).cwiseSqrt();
  if (!(d.minCoeff() > 0.0) || !I.allFinite()) return false;
  const Eigen::MatrixXd Is = d.cwiseInverse().asDiagonal() * I * d.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Is);
  const Eigen::VectorXd& l = eig.eigenvalues();
  if (!(l[0] > 1e-14 * l[n - 1])) return false;
  const Eigen::MatrixXd& V = eig.eigenvectors();
  *out = d.cwiseInverse().asDiagonal() * (V * l.cwiseInverse().asDiagonal() * V.transpose()) *
         d.cwiseInverse().asDiagonal();
  return true;
}

// The Jacobian of every residual block (the fit's order), and the first row
// of each block.
ceres::CRSMatrix EvaluateJacobian(FitProblem& problem, const std::vector<double*>& blocks,
                                  std::vector<int>* row_of_block) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  eo.num_threads = 1;
  int row = 0;
  for (const ResidualBlock& r : problem.residual_blocks()) {
    eo.residual_blocks.push_back(r.id);
    row_of_block->push_back(row);
    row += problem.problem().GetCostFunctionForResidualBlock(r.id)->num_residuals();
  }
  row_of_block->push_back(row);
  ceres::CRSMatrix crs;
  if (!problem.problem().Evaluate(eo, nullptr, nullptr, nullptr, &crs)) {
    throw WorkError(
        "the design's observations cannot be evaluated at the nominal values (a flight that "
        "never reaches its event, or a point behind a camera)");
  }
  return crs;
}

// The rows `rows` of the Jacobian at the columns `cols` (dense; a flight's
// own part of a sparse matrix).
Eigen::MatrixXd Submatrix(const ceres::CRSMatrix& J, const std::vector<int>& rows,
                          const std::vector<int>& cols) {
  std::map<int, int> position;
  for (std::size_t b = 0; b < cols.size(); ++b) position[cols[b]] = static_cast<int>(b);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows.size(), cols.size());
  for (std::size_t a = 0; a < rows.size(); ++a) {
    for (int k = J.rows[rows[a]]; k < J.rows[rows[a] + 1]; ++k) {
      const auto it = position.find(J.cols[k]);
      if (it != position.end()) M(a, it->second) = J.values[k];
    }
  }
  return M;
}

// The information on the shared parameters per copy of the flights, each
// flight's own launch nuisances eliminated, and the camera priors'.
void SetSharedInformation(FitProblem& problem, const std::vector<double*>& blocks,
                          PlanResult* out) {
  std::vector<int> row_of_block;
  const ceres::CRSMatrix J = EvaluateJacobian(problem, blocks, &row_of_block);
  const int n = static_cast<int>(out->parameters.size());
  std::map<std::string, int> flight_of_name;
  for (std::size_t k = 0; k < problem.flights().size(); ++k) {
    flight_of_name[problem.flights()[k].observations->name] = static_cast<int>(k);
  }
  std::vector<std::vector<int>> launch_columns(problem.flights().size());
  out->shared.clear();
  for (int i = 0; i < n; ++i) {
    const FitParameter& p = out->parameters[i];
    if (Shared(p)) {
      out->shared.push_back(i);
    } else {
      launch_columns[flight_of_name.at(p.block)].push_back(i);
    }
  }
  const int ns = static_cast<int>(out->shared.size());
  out->shared_information = Eigen::MatrixXd::Zero(ns, ns);
  out->prior_information = Eigen::MatrixXd::Zero(ns, ns);
  out->shared_ok = true;
  std::vector<std::vector<int>> rows_of_flight(problem.flights().size());
  std::vector<int> prior_rows;
  const auto& rbs = problem.residual_blocks();
  for (std::size_t b = 0; b < rbs.size(); ++b) {
    for (int r = row_of_block[b]; r < row_of_block[b + 1]; ++r) {
      (rbs[b].flight < 0 ? prior_rows : rows_of_flight[rbs[b].flight]).push_back(r);
    }
  }
  const Eigen::MatrixXd Jp = Submatrix(J, prior_rows, out->shared);
  out->prior_information = Jp.transpose() * Jp;
  for (std::size_t k = 0; k < rows_of_flight.size(); ++k) {
    const Eigen::MatrixXd Js = Submatrix(J, rows_of_flight[k], out->shared);
    Eigen::MatrixXd schur = Js.transpose() * Js;
    if (!launch_columns[k].empty()) {
      const Eigen::MatrixXd Jl = Submatrix(J, rows_of_flight[k], launch_columns[k]);
      Eigen::MatrixXd Cinv;
      if (!InvertInformation(Jl.transpose() * Jl, &Cinv)) {
        out->shared_ok = false;
        continue;
      }
      const Eigen::MatrixXd B = Js.transpose() * Jl;
      schur -= B * Cinv * B.transpose();
    }
    out->shared_information += schur;
  }
}

std::vector<CameraCoverage> CoverageOf(const std::vector<Observations>& observations) {
  std::vector<CameraCoverage> out;
  for (const Observations& o : observations) {
    for (std::size_t c = 0; c < o.cameras.size(); ++c) {
      std::vector<double> sigmas;
      for (const FlightObservations& f : o.flights) {
        for (const PixelObservation& p : f.pixels) {
          if (p.camera == static_cast<int>(c)) sigmas.push_back(p.sigma_px);
        }
      }
      CameraCoverage cc;
      cc.name = o.cameras[c].name;
      cc.frames = static_cast<int>(sigmas.size());
      if (!sigmas.empty()) {
        std::sort(sigmas.begin(), sigmas.end());
        cc.median_sigma_px = sigmas[sigmas.size() / 2];
        cc.min_sigma_px = sigmas.front();
        cc.max_sigma_px = sigmas.back();
      }
      out.push_back(cc);
    }
  }
  return out;
}

// The fit's warnings where a predicted number should not be read as it
// stands (fit.cc, SetHonestSigmas, in the plan's tense).
void AddWarnings(PlanResult* out) {
  const int n = out->free_parameters;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double r = out->correlation(a, b);
      if (!(std::abs(r) > 0.99)) continue;
      out->warnings.push_back(out->parameters[a].name + " and " + out->parameters[b].name +
                              " would be correlated at " + Fmt(r, 4) +
                              ": the data would barely tell them apart, and their sigmas are "
                              "large for that reason");
    }
  }
  for (const FitParameter& p : out->parameters) {
    if (p.coefficient && p.sigma > std::abs(p.value)) {
      out->warnings.push_back(p.name + " = " + Fmt(p.value) + " +- " + Fmt(p.sigma, 3) +
                              ": its predicted sigma is larger than its value, so this design "
                              "would not determine it");
    }
  }
}

}  // namespace

PlanResult PlanObservations(const std::vector<Observations>& observations,
                            const FitSettings& settings_in) {
  const auto start = Clock::now();
  FitSettings settings = settings_in;
  settings.start_factor = 1.0;  // the nominal values
  PlanResult out;
  FitProblem problem(observations, settings);
  out.warnings = problem.warnings();
  out.parameters = problem.FreeParameters();
  out.free_parameters = static_cast<int>(out.parameters.size());
  out.observations = problem.ObservationCount();
  out.flights = static_cast<int>(problem.flights().size());
  if (out.free_parameters == 0) {
    throw InputError("nothing to plan: no coefficient, launch or camera quantity is free");
  }
  std::vector<std::string> names;
  for (const FitParameter& p : out.parameters) names.push_back(p.name);
  out.free_line = DescribeFreeParameters(names, out.flights);
  const std::vector<double*> blocks = problem.VariableBlocks();
  // What the fit does after its solve (fit.cc, phases 4 and 5), here at
  // the nominal values.
  SetSharedInformation(problem, blocks, &out);
  const Identifiability id = AnalyseIdentifiability(problem.problem(), blocks, names,
                                                    out.observations, problem.SharedBlocks());
  out.rank = id.rank;
  out.condition = id.condition;
  out.identifiable = id.identifiable;
  out.unidentifiable = id.unidentifiable;
  out.no_effect = id.no_effect;
  for (const std::string& w : id.warnings) out.warnings.push_back(w);
  CovarianceReport cov = ComputeCovariance(problem.problem(), blocks, problem.SharedBlocks(),
                                           out.free_parameters, out.identifiable);
  for (const std::string& w : cov.warnings) out.warnings.push_back(w);
  out.covariance = std::move(cov.covariance);
  out.correlation = std::move(cov.correlation);
  SetEstimates(problem, out.covariance, &out.parameters);
  for (FitParameter& p : out.parameters) p.sigma_scaled = p.sigma;
  AddWarnings(&out);
  out.cameras = CoverageOf(observations);
  for (const Observations& o : observations) {
    for (const std::string& nt : o.notes) out.notes.push_back(nt);
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

PlanResult PlanDesign(const Design& design, const std::vector<std::string>& free) {
  FitSettings settings;
  settings.free = free.empty() ? design.free : free;
  return PlanObservations({DesignObservations(design)}, settings);
}

Observations NoiseFreeObservations(const Observations& observations,
                                   const FitSettings& settings_in) {
  FitSettings settings = settings_in;
  settings.start_factor = 1.0;
  const std::vector<Observations> in = {observations};
  FitProblem problem(in, settings);
  Observations out = observations;
  for (const ResidualBlock& r : problem.residual_blocks()) {
    if (r.kind != ObservationKind::kPixels && r.kind != ObservationKind::kPoints) continue;
    std::vector<double> res(r.num_residuals(), 0.0);
    double cost = 0.0;
    if (!problem.problem().EvaluateResidualBlock(r.id, false, &cost, res.data(), nullptr)) {
      throw WorkError("the observations cannot be evaluated at the nominal values");
    }
    FlightObservations& f = out.flights[r.flight];
    int axis = 0, last = -1;
    for (int j = 0; j < r.num_residuals(); ++j) {
      const int o = r.observation_of[j];
      if (o != last) axis = 0;
      last = o;
      const double delta = res[j] * r.sigma[j];  // model - observed
      const int src = r.source[o];
      if (r.quantity[j] == ResidualQuantity::kPixel) {
        f.pixels[src].uv[axis++] += delta;
      } else if (r.quantity[j] == ResidualQuantity::kSize) {
        f.pixels[src].radius_px += delta;
      } else if (r.quantity[j] == ResidualQuantity::kPoint) {
        f.points[src].position[axis++] += delta;
      }
    }
  }
  return out;
}

double SigmaWithCopies(const PlanResult& plan, int index, long copies) {
  const auto it = std::find(plan.shared.begin(), plan.shared.end(), index);
  if (it == plan.shared.end() || !plan.shared_ok || copies < 1) return std::nan("");
  const int j = static_cast<int>(it - plan.shared.begin());
  const Eigen::MatrixXd I =
      static_cast<double>(copies) * plan.shared_information + plan.prior_information;
  Eigen::MatrixXd C;
  if (!InvertInformation(I, &C)) return std::nan("");
  return std::sqrt(C(j, j)) * ReportScale(plan.parameters[index]);
}

std::vector<int> ParametersNamed(const PlanResult& plan, const std::string& name) {
  std::vector<int> out;
  const bool coefficient = name == "cd" || name == "cl" || name == "cm";
  for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
    const FitParameter& p = plan.parameters[i];
    const bool match = coefficient ? p.coefficient && p.name.size() > name.size() &&
                                         p.name.compare(p.name.size() - name.size() - 1,
                                                        std::string::npos, "." + name) == 0
                                   : p.name == name;
    if (match) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<ThrowsNeeded> ThrowsForTarget(const PlanResult& plan, const std::string& name,
                                          double value, bool relative) {
  const std::vector<int> indices = ParametersNamed(plan, name);
  if (indices.empty()) {
    throw InputError("--target " + name +
                     ": not a free parameter of the plan (free: " + plan.free_line + ")");
  }
  std::vector<ThrowsNeeded> out;
  const bool exact =
      plan.prior_information.cwiseAbs().maxCoeff() == 0.0 || plan.prior_information.size() == 0;
  for (int i : indices) {
    const FitParameter& p = plan.parameters[i];
    if (!Shared(p)) {
      throw InputError("--target " + name + ": " + p.name +
                       " is a launch nuisance of one flight; more throws do not repeat it");
    }
    ThrowsNeeded t;
    t.parameter = p.name;
    t.target_relative = relative ? value : 0.0;
    t.target_sigma = relative ? value * std::abs(p.value) : value;
    t.exact_scaling = exact;
    const double s1 = SigmaWithCopies(plan, i, 1);
    if (!std::isfinite(s1) || !(t.target_sigma > 0)) {
      t.note = !(t.target_sigma > 0)
                   ? "a relative target needs a nominal value other than 0"
                   : "not determined by this design: more copies of it do not help";
      out.push_back(t);
      continue;
    }
    constexpr long kMaxCopies = 1000000000;
    long n = 1;
    if (exact) {
      const double need = std::ceil((s1 / t.target_sigma) * (s1 / t.target_sigma) - 1e-9);
      n = static_cast<long>(std::min<double>(std::max(need, 1.0), kMaxCopies));
    } else {
      long lo = 0, hi = 1;
      while (hi < kMaxCopies && !(SigmaWithCopies(plan, i, hi) <= t.target_sigma)) {
        lo = hi;
        hi *= 2;
      }
      hi = std::min(hi, kMaxCopies);
      while (hi - lo > 1) {
        const long mid = lo + (hi - lo) / 2;
        (SigmaWithCopies(plan, i, mid) <= t.target_sigma ? hi : lo) = mid;
      }
      n = hi;
    }
    t.sigma = SigmaWithCopies(plan, i, n);
    if (!(t.sigma <= t.target_sigma * (1 + 1e-9))) {
      t.note = "not reached with " + std::to_string(kMaxCopies) + " copies of the design";
      out.push_back(t);
      continue;
    }
    t.copies = n;
    t.throws = n * plan.flights;
    t.note = exact ? "sigma scales as 1/sqrt(n) for n copies of the design's " +
                         std::to_string(plan.flights) + " throw(s): n = ceil((" + Fmt(s1, 3) +
                         " / " + Fmt(t.target_sigma, 3) + ")^2)"
                   : "the camera priors do not repeat with the throws: n from the "
                     "information of n copies plus the priors";
    out.push_back(t);
  }
  return out;
}

double LogDetCoefficientCovariance(const PlanResult& plan) {
  std::vector<int> c;
  for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
    if (plan.parameters[i].coefficient) c.push_back(static_cast<int>(i));
  }
  if (c.empty() || !plan.identifiable) return std::numeric_limits<double>::infinity();
  Eigen::MatrixXd C(c.size(), c.size());
  for (std::size_t a = 0; a < c.size(); ++a) {
    for (std::size_t b = 0; b < c.size(); ++b) C(a, b) = plan.covariance(c[a], c[b]);
  }
  if (!C.allFinite()) return std::numeric_limits<double>::infinity();
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
}

nlohmann::json PlanJson(const PlanResult& r) {
  nlohmann::json parameters = nlohmann::json::object();
  const int n = static_cast<int>(r.parameters.size());
  nlohmann::json names = nlohmann::json::array(), cov = nlohmann::json::array(),
                 cor = nlohmann::json::array();
  for (int a = 0; a < n; ++a) {
    const FitParameter& p = r.parameters[a];
    parameters[p.name] = {
        {"value", p.value},
        {"sigma", FiniteOrNull(p.sigma)},
        {"relative_sigma", FiniteOrNull(p.value != 0 ? p.sigma / std::abs(p.value) : std::nan(""))},
        {"kind", p.coefficient ? "coefficient"
                 : p.camera    ? "camera"
                               : "launch"}};
    names.push_back(p.name);
    nlohmann::json row = nlohmann::json::array(), crow = nlohmann::json::array();
    for (int b = 0; b < n; ++b) {
      row.push_back(FiniteOrNull(r.covariance(a, b)));
      crow.push_back(FiniteOrNull(r.correlation(a, b)));
    }
    cov.push_back(row);
    cor.push_back(crow);
  }
  nlohmann::json cameras = nlohmann::json::object();
  for (const CameraCoverage& c : r.cameras) {
    cameras[c.name] = {{"frames", c.frames},
                       {"median_sigma_px", c.median_sigma_px},
                       {"min_sigma_px", c.min_sigma_px},
                       {"max_sigma_px", c.max_sigma_px}};
  }
  nlohmann::json j = {
      {"free", r.free_line},
      {"flights", r.flights},
      {"observations", r.observations},
      {"free_parameters", r.free_parameters},
      {"cameras", cameras},
      {"parameters", parameters},
      {"covariance",
       {{"parameters", names},
        {"matrix", cov},
        {"correlation", cor},
        {"rank", r.rank},
        {"condition", FiniteOrNull(r.condition)},
        {"identifiable", r.identifiable},
        {"units",
         "block units: coefficients, m/s, rad, m, rad/s, s, m/s^2, kg/m^3; cameras px, m, rad"}}},
      {"log_det_coefficient_covariance", FiniteOrNull(LogDetCoefficientCovariance(r))},
      {"warnings", r.warnings},
      {"notes", r.notes},
      {"seconds", r.seconds}};
  if (!r.identifiable) j["unidentifiable"] = r.unidentifiable;
  if (!r.no_effect.empty()) j["no_effect"] = r.no_effect;
  return j;
}

std::string PlanSummary(const PlanResult& r) {
  std::ostringstream s;
  s << "plan: " << r.free_line << "\n";
  s << "plan: Cramer-Rao bound at the nominal values, " << r.flights << " flight"
    << (r.flights == 1 ? "" : "s");
  for (const CameraCoverage& c : r.cameras) {
    s << "; " << c.name << " " << c.frames << " frames";
    if (c.frames) {
      s << " at " << Fmt(c.min_sigma_px, 3);
      if (c.max_sigma_px > c.min_sigma_px) s << "-" << Fmt(c.max_sigma_px, 3);
      s << " px";
    }
  }
  s << "\n";
  s << "  parameter                 value        sigma        relative\n";
  const bool many = r.parameters.size() > 40;
  int hidden = 0;
  for (const FitParameter& p : r.parameters) {
    if (many && !p.coefficient) {
      ++hidden;
      continue;
    }
    char b[200];
    const double rel = p.value != 0 ? p.sigma / std::abs(p.value) : std::nan("");
    std::snprintf(b, sizeof b, "  %-24s %-12.6g %-12.4g %s\n", p.name.c_str(), p.value, p.sigma,
                  std::isfinite(rel) ? (Fmt(100 * rel, 3) + "%").c_str() : "-");
    s << b;
  }
  if (hidden) s << "  (" << hidden << " launch nuisances: see the plan's parameters)\n";
  char b[200];
  std::snprintf(b, sizeof b, "  %d observations, %d free, rank %d, condition %.3g\n",
                r.observations, r.free_parameters, r.rank, r.condition);
  s << b;
  // Correlations the reader should know of (the full matrix is in the JSON).
  for (int a = 0; a < r.free_parameters; ++a) {
    for (int c = a + 1; c < r.free_parameters; ++c) {
      const double x = r.correlation(a, c);
      if (std::abs(x) > 0.5 && std::abs(x) <= 0.99 && !many) {
        s << "  correlation " << r.parameters[a].name << " / " << r.parameters[c].name << " "
          << Fmt(x, 3) << "\n";
      }
    }
  }
  if (!r.identifiable) {
    s << "  NOT IDENTIFIABLE:\n";
    for (const std::string& u : r.unidentifiable) s << "    " << u << "\n";
  }
  for (const std::string& w : r.warnings) s << "  warning: " << w << "\n";
  for (const std::string& nt : r.notes) s << "  note: " << nt << "\n";
  return s.str();
}

}  // namespace aerofit
