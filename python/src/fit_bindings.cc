// fit, invariance and the importers: fit/ from Python, as `aerofit fit`,
// `aerofit invariance` and `aerofit import` call it (tools/cmd_fit.cc,
// cmd_invariance.cc, cmd_import.cc).
#include <pybind11/stl.h>

#include <sstream>

#include "aerofit/fit/fit.h"
#include "aerofit/fit/fit_report.h"
#include "aerofit/fit/invariance.h"
#include "aerofit/fit/launch_parameters.h"
#include "aerofit/fit/measurement_import.h"
#include "aerofit/fit/observations.h"
#include "bindings.h"
#if AEROFIT_WITH_VISION
#include "aerofit/vision/camera_file.h"
#endif

namespace aerofit::python {
namespace {

// The observations of one source: as the aerofit program reads them
// (tools/support/observation_files.cc), with OpenCV camera files when the
// module has vision.
Observations ObservationsFrom(py::handle value, py::handle base_dir) {
#if AEROFIT_WITH_VISION
  const OpenCvCameraReader reader = LoadOpenCvCamera;
#else
  const OpenCvCameraReader reader = nullptr;
#endif
  const JsonSource src = ReadJsonSource(value, base_dir, "observations");
  if (src.is_file) return LoadObservations(src.file, reader);
  return ParseObservations(src.json, src.file, src.base_dir, reader);
}

// One source, or a list or tuple of them (as several files on the command line).
std::vector<Observations> ObservationsList(py::handle value, py::handle base_dir) {
  std::vector<Observations> out;
  if (PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())) {
    for (py::handle v : value) out.push_back(ObservationsFrom(v, base_dir));
    if (out.empty()) throw InputError("observations: expected at least one");
  } else {
    out.push_back(ObservationsFrom(value, base_dir));
  }
  return out;
}

// "cd,cm" or ["cd", "cm"] (or ["cd,cm"]), as --free takes them.
std::vector<std::string> NameList(py::handle value, const char* what) {
  std::vector<std::string> in;
  if (value.is_none()) return in;
  if (PyUnicode_Check(value.ptr())) {
    in.push_back(value.cast<std::string>());
  } else if (PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())) {
    for (py::handle v : value) {
      if (!PyUnicode_Check(v.ptr())) {
        throw py::type_error(std::string(what) + ": expected names (str)");
      }
      in.push_back(v.cast<std::string>());
    }
  } else {
    throw py::type_error(std::string(what) + ": expected a str or a list of str");
  }
  std::vector<std::string> out;
  for (const std::string& s : in) {
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (!item.empty()) out.push_back(item);
    }
  }
  return out;
}

void SetMagnusLaw(const std::optional<std::string>& name, FitSettings* s) {
  if (!name) return;
  MagnusLaw law;
  if (!ParseMagnusLaw(*name, &law)) {
    throw InputError("--magnus-law " + *name + ": expected paper or linear");
  }
  s->magnus_law = law;
}

py::array_t<double> MatrixOf(const Eigen::MatrixXd& M) {
  std::vector<double> d(M.size());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      d.data(), M.rows(), M.cols()) = M;
  return OwnedArray(std::move(d), {M.rows(), M.cols()});
}

py::dict ParameterDict(const FitParameter& p) {
  py::dict d;
  d["name"] = p.name;
  d["block"] = p.block;
  d["value"] = p.value;
  d["sigma"] = p.sigma;
  d["sigma_scaled"] = p.sigma_scaled;
  d["coefficient"] = p.coefficient;
  d["camera"] = p.camera;
  return d;
}

using FitPtr = std::shared_ptr<const FitResult>;

FitPtr RunFit(std::vector<Observations>&& obs, const FitSettings& s) {
  auto r = std::make_shared<FitResult>();
  {
    py::gil_scoped_release release;
    try {
      *r = FitObservations(obs, s);
    } catch (const InputError&) {
      throw;
    } catch (const WorkError& e) {
      throw FitFailed(e.what());
    }
  }
  return r;
}

void BindFitResult(py::module_& m) {
  py::class_<FitResult, std::shared_ptr<FitResult>>(m, "FitResult", R"doc(
The result of aerofit.fit: the estimates with their covariance, the
goodness of fit and the aerofit.fit/1 report (to_dict(), as `aerofit fit
--out`).)doc")
      .def_readonly("converged", &FitResult::converged,
                    "Whether the solver finished (a fit that did not is a FitError unless "
                    "raise_on_failure=False).")
      .def_readonly("termination", &FitResult::termination, "The solver's message.")
      .def_readonly("iterations", &FitResult::iterations, "Solver iterations.")
      .def_readonly("chi2", &FitResult::chi2,
                    "Chi-square of the normalised residuals at the estimates.")
      .def_readonly("dof", &FitResult::dof,
                    "Degrees of freedom: observations minus free parameters.")
      .def_readonly("chi2_reduced", &FitResult::chi2_reduced, "chi2 / dof.")
      .def_readonly("aic", &FitResult::aic, "Akaike information criterion.")
      .def_readonly("bic", &FitResult::bic, "Bayesian information criterion.")
      .def_readonly("rank", &FitResult::rank,
                    "Rank of the Jacobian of the residuals (identifiability).")
      .def_readonly("condition", &FitResult::condition, "Condition number of the scaled Jacobian.")
      .def_readonly("identifiable", &FitResult::identifiable,
                    "Whether every free parameter is determined (rank = free parameters).")
      .def_readonly("observations", &FitResult::observations, "Number of residuals fitted.")
      .def_readonly("warnings", &FitResult::warnings,
                    "Warnings in words (a coefficient at its bound, poor conditioning, ...).")
      .def_readonly("notes", &FitResult::notes,
                    "Notes on the data (intervals fitted as midpoints, notes of the files).")
      .def_readonly("downweighted", &FitResult::downweighted,
                    "Observations the robust loss down-weighted.")
      .def_property_readonly(
          "parameters",
          [](const FitResult& r) {
            py::list l;
            for (const FitParameter& p : r.parameters) l.append(ParameterDict(p));
            return l;
          },
          "The free parameters in covariance order: dicts with name, block, value, sigma, "
          "sigma_scaled, coefficient, camera (report units: degrees for angles).")
      .def_property_readonly(
          "names",
          [](const FitResult& r) {
            std::vector<std::string> n;
            for (const FitParameter& p : r.parameters) n.push_back(p.name);
            return n;
          },
          "The free parameters' names (\"prism.cd\", \"F1.speed\").")
      .def_property_readonly(
          "values",
          [](const FitResult& r) {
            std::vector<double> v;
            for (const FitParameter& p : r.parameters) v.push_back(p.value);
            const py::ssize_t n = static_cast<py::ssize_t>(v.size());
            return OwnedArray(std::move(v), {n});
          },
          "The estimates, in the order of `names`.")
      .def_property_readonly(
          "sigmas",
          [](const FitResult& r) {
            std::vector<double> v;
            for (const FitParameter& p : r.parameters) v.push_back(p.sigma);
            const py::ssize_t n = static_cast<py::ssize_t>(v.size());
            return OwnedArray(std::move(v), {n});
          },
          "Their formal standard deviations (sigma_scaled in `parameters`).")
      .def_property_readonly(
          "covariance", [](const FitResult& r) { return MatrixOf(r.covariance.ToDense()); },
          "Covariance of the free parameters in block units (the report's covariance.matrix), "
          "(n, n); NaN where not computed "
          "(above 150 free parameters: only the coefficients' rows and each flight's own block).")
      .def_property_readonly(
          "correlation", [](const FitResult& r) { return MatrixOf(r.correlation.ToDense()); },
          "Correlation matrix of the free parameters, (n, n).")
      .def_property_readonly(
          "coefficients",
          [](const FitResult& r) {
            py::dict d;
            for (const auto& [block, c] : r.coefficients) {
              const auto& s = r.coefficient_sigmas.at(block);
              py::dict b;
              const std::vector<std::string>& names = r.coefficient_names.at(block);
              for (std::size_t i = 0; i < c.size(); ++i) {
                if (names[i].rfind("unused", 0) == 0) continue;
                b[py::str(names[i])] = py::make_tuple(c[i], s[i]);
              }
              d[py::str(block)] = b;
            }
            return d;
          },
          "Per coefficient block (family or object): {cd: (value, sigma), cl: ..., cm: ...}.")
      .def_property_readonly(
          "summary", [](const FitResult& r) { return FitSummary(r); },
          "The summary `aerofit fit` prints on stderr.")
      .def(
          "to_dict", [](const FitResult& r) { return FromJson(r.report); },
          "The aerofit.fit/1 report (docs/FORMATS.md) as a dict.")
      .def("__repr__", [](const FitResult& r) {
        return std::string("<aerofit.FitResult: ") + (r.converged ? "converged" : "NOT converged") +
               ", " + std::to_string(r.parameters.size()) +
               " free parameters, chi2_reduced = " + std::to_string(r.chi2_reduced) + ">";
      });
}

struct ImportCommon {
  std::optional<double> rho;
  std::optional<int> n_lat, n_lon;
  std::optional<std::string> magnus_law;
};

// As ApplyBall in tools/cmd_import.cc.
void ApplyBall(const ImportCommon& o, BallImportOptions* b) {
  if (o.rho) {
    if (!(*o.rho > 0.0 && *o.rho < 100.0)) throw InputError("--rho: expected 0 < rho < 100 kg/m^3");
    b->rho = *o.rho;
  }
  if (o.n_lat || o.n_lon) {
    const int lat = o.n_lat.value_or(b->n_lat), lon = o.n_lon.value_or(b->n_lon);
    if (lat < 2 || lon < 3 || lat > 400 || lon > 400) {
      throw InputError("--n-lat/--n-lon: expected 2..400 and 3..400");
    }
    b->n_lat = lat;
    b->n_lon = lon;
  }
  if (o.magnus_law && !ParseMagnusLaw(*o.magnus_law, &b->magnus_law)) {
    throw InputError("--magnus-law " + *o.magnus_law + ": expected paper or linear");
  }
}

struct SpinErrorArgs {
  std::optional<double> relative, angle_deg, gyro_deg;
};

// As ApplySpin in tools/cmd_import.cc: fixed or prior, the error only with
// prior, each value checked (the messages name the command line's flags).
void ApplySpin(const std::string& spin, const SpinErrorArgs& a, MeasuredSpin* out, SpinError* e) {
  if (spin == "prior") {
    *out = MeasuredSpin::kPrior;
  } else if (spin != "fixed") {
    throw InputError("--spin " + spin + ": expected fixed or prior");
  }
  if (!a.relative && !a.angle_deg && !a.gyro_deg) return;
  if (*out != MeasuredSpin::kPrior) {
    throw InputError(
        "--spin-relative-sigma, --spin-angle-sigma-deg, --gyro-sigma-deg: the error of the "
        "measured spin, only with --spin prior");
  }
  if (a.relative) e->relative_sigma = *a.relative;
  if (a.angle_deg) e->angle_sigma_deg = *a.angle_deg;
  if (a.gyro_deg) e->gyro_sigma_deg = *a.gyro_deg;
  CheckSpinError(*e);
}

void CheckBall(std::optional<double> mass, std::optional<double> radius, double sigma) {
  if (mass.value_or(1) <= 0 || radius.value_or(1) <= 0 || sigma < 0 || !std::isfinite(sigma)) {
    throw InputError("--mass, --radius and --sigma must be positive");
  }
}

template <typename F>
py::object Imported(F&& run) {
  ImportedObservations r;
  {
    py::gil_scoped_release release;
    r = run();
  }
  return FromJson(r.observations);
}

constexpr const char* kImportDoc =
    "\nReturns the aerofit.observations/1 document as a dict (what `aerofit import` writes), "
    "ready for aerofit.fit. Options as on the command line (docs/FORMATS.md); None keeps the "
    "reader's default. Every assumption goes into the document's notes.";

}  // namespace

void BindFit(py::module_& m) {
  BindFitResult(m);

  m.def(
      "fit",
      [](py::object observations, py::object free, std::optional<std::string> magnus_law,
         bool per_object, const std::string& robust, double robust_scale, int max_iterations,
         bool numeric_diff, bool verbose, py::object base_dir, bool raise_on_failure, int bootstrap,
         unsigned bootstrap_seed, int threads, bool polish) {
        FitSettings s;
        s.free = NameList(free, "free");
        std::vector<Observations> obs = ObservationsList(observations, base_dir);
        SetMagnusLaw(magnus_law, &s);
        s.sharing = per_object ? CoefficientSharing::kObject : CoefficientSharing::kFamily;
        if (!ParseRobustLoss(robust, &s.robust_loss)) {
          throw InputError("--robust " + robust + ": expected none, huber or cauchy");
        }
        if (!(robust_scale > 0) || !std::isfinite(robust_scale)) {
          throw InputError("robust_scale: expected a positive number of sigmas");
        }
        if (max_iterations < 1) throw InputError("max_iterations: expected at least 1");
        s.robust_scale = robust_scale;
        s.max_iterations = max_iterations;
        s.differentiation =
            numeric_diff ? Differentiation::kNumericCentral : Differentiation::kAutomatic;
        s.verbose = verbose;
        if (bootstrap < 0 || bootstrap > 100000) {
          throw InputError("bootstrap: expected a number of refits from 0 to 100000");
        }
        if (threads < 0 || threads > 1024) {
          throw InputError("threads: expected 0 (every core) to 1024");
        }
        s.bootstrap = bootstrap;
        s.bootstrap_seed = bootstrap_seed;
        s.threads = threads;
        s.polish_nuisances = polish;
        FitPtr r = RunFit(std::move(obs), s);
        if (!r->converged && raise_on_failure) {
          throw FitFailed("the fit did not converge (" + r->termination + ")");
        }
        return std::const_pointer_cast<FitResult>(r);
      },
      py::arg("observations"), py::arg("free") = py::none(), py::arg("magnus_law") = py::none(),
      py::arg("per_object") = false, py::arg("robust") = "none", py::arg("robust_scale") = 2.0,
      py::arg("max_iterations") = 200, py::arg("numeric_diff") = false, py::arg("verbose") = false,
      py::arg("base_dir") = py::none(), py::arg("raise_on_failure") = true,
      py::arg("bootstrap") = 0, py::arg("bootstrap_seed") = 1u, py::arg("threads") = 0,
      py::arg("polish") = false, R"doc(
Fits elemental coefficients (and launch nuisances) to observations, as
`aerofit fit`.

observations: an observations file's path, a JSON string or a dict
(aerofit.observations/1; priors and camera priors are given there), or a
list of them. free: "cd,cm" or ["cd", "cm", "F1.speed", ...] (the --free
grammar of docs/FORMATS.md; None: the defaults). magnus_law: "paper" or
"linear" (None: the scenarios'). per_object: coefficients per object
instead of per element family. robust: "none", "huber" or "cauchy", with
robust_scale in sigmas. numeric_diff: central differences instead of
automatic ones. bootstrap: N refits to resamplings of the flights
(sigma_bootstrap in the report, beside sigma_sandwich), drawn from
bootstrap_seed, on `threads` threads (0: every core). polish: the nuisance
polish of `fit --polish` (each flight's launch nuisances refitted alone from
several starts; the report's "polish"). Returns a FitResult. Raises FitError when the fit does not
converge (unless raise_on_failure=False) or cannot run, InputError for bad
input. The GIL is released while it runs.)doc");

  py::class_<InvarianceResult, std::shared_ptr<InvarianceResult>>(m, "InvarianceResult", R"doc(
The result of aerofit.invariance: per-object estimates, the shared fit, the
Wald and likelihood-ratio tests of equality and a verdict; to_dict() is the
aerofit.invariance/1 report.)doc")
      .def_readonly("verdict", &InvarianceResult::verdict, "The verdict in words.")
      .def_property_readonly(
          "shared", [](const InvarianceResult& r) { return std::make_shared<FitResult>(r.shared); },
          "The fit with shared coefficients (a FitResult).")
      .def_property_readonly(
          "objects", [](const InvarianceResult& r) { return FromJson(r.report["objects"]); },
          "The per-object estimates, as in the report.")
      .def_property_readonly(
          "wald",
          [](const InvarianceResult& r) {
            return py::dict(py::arg("statistic") = r.wald.statistic, py::arg("dof") = r.wald.dof,
                            py::arg("p_value") = r.wald.p_value,
                            py::arg("available") = r.wald.available);
          },
          "The Wald test of equality: statistic, dof, p_value, available.")
      .def_property_readonly(
          "likelihood_ratio",
          [](const InvarianceResult& r) {
            const EqualityTest& t = r.likelihood_ratio;
            return py::dict(py::arg("statistic") = t.statistic, py::arg("dof") = t.dof,
                            py::arg("p_value") = t.p_value, py::arg("available") = t.available);
          },
          "The likelihood-ratio test of equality: statistic, dof, p_value, available.")
      .def(
          "to_dict", [](const InvarianceResult& r) { return FromJson(r.report); },
          "The aerofit.invariance/1 report as a dict.");

  m.def(
      "invariance",
      [](py::object observations, py::object free, std::optional<std::string> magnus_law,
         py::object base_dir) {
        std::vector<Observations> obs = ObservationsList(observations, base_dir);
        FitSettings s;
        s.free = NameList(free, "free");
        SetMagnusLaw(magnus_law, &s);
        auto r = std::make_shared<InvarianceResult>();
        {
          py::gil_scoped_release release;
          try {
            *r = TestInvariance(obs, s);
          } catch (const InputError&) {
            throw;
          } catch (const WorkError& e) {
            throw FitFailed(e.what());
          }
        }
        return r;
      },
      py::arg("observations"), py::arg("free") = py::none(), py::arg("magnus_law") = py::none(),
      py::arg("base_dir") = py::none(), R"doc(
Tests whether objects share the same elemental coefficients, as `aerofit
invariance`: fits each object (the flights' `object`) alone and all of them
with shared coefficients. observations: one source or a list (as for fit).
free: default cd, cm (cl for discs). Returns an InvarianceResult.)doc");

  m.def(
      "import_spindoe",
      [](py::object path, const std::string& spin, const std::string& segments,
         std::optional<double> mass, std::optional<double> radius, double sigma, int max_flights,
         double max_spin, std::optional<double> rho, std::optional<int> n_lat,
         std::optional<int> n_lon, std::optional<std::string> magnus_law,
         std::optional<double> spin_relative_sigma, std::optional<double> spin_angle_sigma_deg,
         std::optional<double> gyro_sigma_deg) {
        CheckBall(mass, radius, sigma);
        if (max_flights < 0) throw InputError("--max-flights: expected a count >= 0");
        SpinDoeImportOptions o;
        ApplyBall({rho, n_lat, n_lon, magnus_law}, &o.ball);
        ApplySpin(spin, {spin_relative_sigma, spin_angle_sigma_deg, gyro_sigma_deg}, &o.spin,
                  &o.spin_error);
        if (segments == "all") {
          o.segments = Segments::kAll;
        } else if (segments != "first") {
          throw InputError("--segments " + segments + ": expected first or all");
        }
        if (mass) o.mass = *mass;
        if (radius) o.radius = *radius;
        o.sigma = sigma;
        o.max_flights = max_flights;
        o.max_spin = max_spin;
        if (!(o.max_spin > 0)) throw InputError("--max-spin: expected > 0 rad/s");
        const std::string p = PathString(path, "path");
        return Imported([&] { return ImportSpinDoe(p, o); });
      },
      py::arg("path"), py::kw_only(), py::arg("spin") = "fixed", py::arg("segments") = "first",
      py::arg("mass") = py::none(), py::arg("radius") = py::none(), py::arg("sigma") = 0.0,
      py::arg("max_flights") = 0, py::arg("max_spin") = 600.0, py::arg("rho") = py::none(),
      py::arg("n_lat") = py::none(), py::arg("n_lon") = py::none(),
      py::arg("magnus_law") = py::none(), py::arg("spin_relative_sigma") = py::none(),
      py::arg("spin_angle_sigma_deg") = py::none(), py::arg("gyro_sigma_deg") = py::none(),
      (std::string("SpinDOE table-tennis trajectories (a folder with index.csv), as `aerofit "
                   "import spindoe`. spin: fixed or prior (a spin_prior of the measurement's "
                   "error: spin_relative_sigma, spin_angle_sigma_deg, gyro_sigma_deg, default "
                   "0.01, 2.4, 2.4); segments: first or all; sigma 0: estimated.") +
       kImportDoc)
          .c_str());

  m.def(
      "import_statcast",
      [](py::object path, py::object pitch_types, std::optional<double> mass,
         std::optional<double> radius, std::optional<double> sigma, int max_flights, int points,
         std::optional<double> rho, std::optional<int> n_lat, std::optional<int> n_lon,
         std::optional<std::string> magnus_law, const std::string& spin,
         std::optional<double> spin_relative_sigma, std::optional<double> spin_angle_sigma_deg,
         std::optional<double> gyro_sigma_deg) {
        CheckBall(mass, radius, sigma.value_or(0));
        if (max_flights < 0) throw InputError("--max-flights: expected a count >= 0");
        StatcastImportOptions o;
        ApplyBall({rho, n_lat, n_lon, magnus_law}, &o.ball);
        ApplySpin(spin, {spin_relative_sigma, spin_angle_sigma_deg, gyro_sigma_deg}, &o.spin,
                  &o.spin_error);
        if (rho) o.park_air = false;  // as --rho: every pitch at rho, whatever the park
        if (mass) o.mass = *mass;
        if (radius) o.radius = *radius;
        if (sigma && *sigma > 0) o.sigma = *sigma;
        o.max_pitches = max_flights;
        o.points = points;
        o.pitch_types = NameList(pitch_types, "pitch_types");
        const std::string p = PathString(path, "path");
        return Imported([&] { return ImportStatcast(p, o); });
      },
      py::arg("path"), py::kw_only(), py::arg("pitch_types") = py::none(),
      py::arg("mass") = py::none(), py::arg("radius") = py::none(), py::arg("sigma") = py::none(),
      py::arg("max_flights") = 0, py::arg("points") = 12, py::arg("rho") = py::none(),
      py::arg("n_lat") = py::none(), py::arg("n_lon") = py::none(),
      py::arg("magnus_law") = py::none(), py::arg("spin") = "fixed",
      py::arg("spin_relative_sigma") = py::none(), py::arg("spin_angle_sigma_deg") = py::none(),
      py::arg("gyro_sigma_deg") = py::none(),
      (std::string("Statcast pitch exports (a CSV), as `aerofit import statcast`. "
                   "pitch_types: \"FF,SI\" or a list (None: all). Each pitch in its home "
                   "team's ballpark air when the export has home_team; rho: that density for "
                   "every pitch instead. spin: fixed or prior (a spin_prior: "
                   "spin_relative_sigma, spin_angle_sigma_deg, gyro_sigma_deg, default 0.05, 5, "
                   "30).") +
       kImportDoc)
          .c_str());

  m.def(
      "import_tracker",
      [](py::object path, std::optional<std::string> object, std::optional<double> mass,
         std::optional<double> radius, double sigma, std::optional<double> rho,
         std::optional<int> n_lat, std::optional<int> n_lon,
         std::optional<std::string> magnus_law) {
        CheckBall(mass, radius, sigma);
        TrackerImportOptions o;
        ApplyBall({rho, n_lat, n_lon, magnus_law}, &o.ball);
        if (mass) o.mass = *mass;
        if (radius) o.radius = *radius;
        if (object) o.object = *object;
        o.sigma = sigma;
        const std::string p = PathString(path, "path");
        return Imported([&] { return ImportTracker(p, o); });
      },
      py::arg("path"), py::kw_only(), py::arg("object") = py::none(), py::arg("mass") = py::none(),
      py::arg("radius") = py::none(), py::arg("sigma") = 0.0, py::arg("rho") = py::none(),
      py::arg("n_lat") = py::none(), py::arg("n_lon") = py::none(),
      py::arg("magnus_law") = py::none(),
      (std::string("OSP Tracker ball-drop tables (a .tsv/.txt or a folder), as `aerofit import "
                   "tracker`.") +
       kImportDoc)
          .c_str());
}

}  // namespace aerofit::python
