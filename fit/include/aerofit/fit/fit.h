// Identifying the elemental coefficients (and launch nuisances) of one or
// more observation files: the entry point of the fit library.
//
// FitObservations runs the fit as a sequence of phases, each in its own file
// pair (in the manner of Ceres' problem.h, solver.h, covariance.h):
//   1. the flights and their parameter blocks, and what is free
//      (fit_problem.h, free_parameters.h);
//   2. the solve, with the coefficients' bounds held by an active set
//      (bounded_solve.h) and, if asked, robust reweighting of single
//      observations (robust_reweighting.h) and the nuisance polish
//      (nuisance_polish.h);
//   3. chi-square and each flight's residuals (fit_problem.h);
//   4. identifiability: the rank of the Jacobian (identifiability.h);
//   5. the covariance of the free parameters (covariance_report.h);
//   6. information criteria, fitted scenarios, the report
//      (fit_report.h: aerofit.fit/1 and the summary).
#ifndef AEROFIT_FIT_FIT_H_
#define AEROFIT_FIT_FIT_H_

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aerofit/core/scenario.h"
#include "aerofit/fit/covariance_matrix.h"
#include "aerofit/fit/differentiation.h"
#include "aerofit/fit/observations.h"

namespace aerofit {

// Whose coefficients are shared: one block per element family (prism,
// surface: the paper's claim), or one block per object.
enum class CoefficientSharing { kFamily, kObject };

// Robust reweighting of single observations (robust_reweighting.h).
enum class RobustLoss { kNone, kHuber, kCauchy };
const char* RobustLossName(RobustLoss loss);  // "none", "huber", "cauchy"
bool ParseRobustLoss(const std::string& name, RobustLoss* loss);

struct FitSettings {
  // --free: coefficient names (`cd`, `surface.cm`, `tennis.cd`) and launch
  // names (`speed`, `F1.spin`), exactly what is free (free_parameters.h).
  // Empty: cd and cm of every block and cl of prism blocks, and each
  // flight's free_launch.
  std::vector<std::string> free;
  std::optional<MagnusLaw> magnus_law;  // default: each scenario's
  CoefficientSharing sharing = CoefficientSharing::kFamily;
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_scale = 2.0;  // in units of the observation's sigma
  int max_iterations = 200;
  Differentiation differentiation = Differentiation::kAutomatic;
  // Start values: the free coefficients of the scenarios times this factor.
  double start_factor = 1.0;
  bool verbose = false;
  // --bootstrap N: refits to N resamplings of the flights (bootstrap.h),
  // drawn from a generator seeded with bootstrap_seed.
  int bootstrap = 0;
  unsigned bootstrap_seed = 1;
  // --polish: after the pooled solve, each flight's launch nuisances
  // refitted alone at the shared values from several starts, and the pooled
  // solve again, until a round gains nothing (nuisance_polish.h).
  bool polish_nuisances = false;
  // Threads for independent fits (the bootstrap's refits, `--per-flight`),
  // and for the residual evaluations of a large pooled fit (more than
  // kLargeProblem free parameters; each flight's simulation is independent);
  // 0: the machine's cores.
  int threads = 0;
};

// The nuisance polish (nuisance_polish.h): the starts a flight's nuisances
// are refitted from, and what one round did.
// kTurnedSpin: the measured spin's axis turned by 90 or 180 degrees (five
// starts).
enum class PolishStart { kPooled, kGiven, kMeasuredSpin, kTurnedSpin };
constexpr int kPolishStartCount = 4;

struct PolishRound {
  // 2 x the pooled cost (chi-square with any robust weights applied):
  // before the round, after the flights' nuisances were replaced, and after
  // the pooled solve that followed (equal to `polished` when none ran).
  double chi2_before = 0.0, chi2_polished = 0.0, chi2_solved = 0.0;
  int flights = 0;  // flights with free nuisances
  int moved = 0;    // flights whose nuisances were replaced
  // Of the moved flights, how many from each start (by PolishStart).
  int moved_from[kPolishStartCount] = {};
  // Flight-alone fits that failed (a non-finite flight) or could not be
  // set up; their flights keep the pooled nuisances.
  int failed = 0;
  long simulations = 0;
};

struct FitParameter {
  std::string name;   // "surface.cd", "F1.speed"
  std::string block;  // block key: family/object, or flight name
  int index = 0;      // index in its block
  bool coefficient = false;
  bool camera = false;              // a camera quantity (camera_parameters.h)
  double value = 0.0, sigma = 0.0;  // report units (degrees for angles)
  // sigma x sqrt(reduced chi-square) when that exceeds 1 (else sigma): the
  // sigma that holds when the misfit is larger than the data's sigmas say.
  double sigma_scaled = 0.0;
  // Shared parameters (coefficients, cameras): the flight-clustered
  // sandwich sigma (sandwich_covariance.h) and the bootstrap's over flights
  // (bootstrap.h), report units; NaN when not computed.
  double sigma_sandwich = std::nan("");
  double sigma_bootstrap = std::nan("");
};

// One frame's pixel residuals (model - measurement), for plots.
struct PixelResidualOfFrame {
  double t = 0.0;
  std::string camera;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();     // measured [px]
  double du = 0.0, dv = 0.0, sigma_px = 0.0;        // px
  double dr = std::nan(""), sigma_radius_px = 0.0;  // apparent size, when measured
};

struct FlightFitResiduals {
  std::string name;
  int n_endpoints = 0, n_points = 0, n_pixels = 0, n_sizes = 0, n_static = 0;
  double rms_endpoints = 0.0;  // m (or s)
  double rms_static = 0.0;     // static rows, in coefficient units
  double rms_points_m = 0.0;
  double rms_pixels = 0.0;
  double rms_size_px = 0.0;  // apparent size
  double chi2 = 0.0;
  std::vector<PixelResidualOfFrame> frames;  // pixels, in time order per camera
  // A flight with a spin_prior and a free spin: how far the data pulled the
  // spin, the angle of the fitted axis from the measured one [deg] and
  // |w| / |w_m| (chi2 above leaves the prior out).
  bool has_spin_prior = false;
  double spin_angle_deg = 0.0, spin_magnitude_ratio = 0.0;
};

// How the fitted camera agrees with a fact clicked in its frames
// (observations.h, SceneFactObservation): the misfit of each of its
// residuals in its own units (degrees for the line and the horizon, metres
// for plane points) and in sigmas.
struct SceneFactFitResidual {
  std::string key, kind, camera;
  std::vector<double> misfit, sigma, z;
  std::string unit;  // "deg" or "m"
};

// A static row after the fit (observations.h, StaticObservation): the
// element model beside the table at the row's conditions.
struct StaticFitResidual {
  std::string flight, key, table, quantity, variable;
  double x = 0.0, alpha_deg = 0.0, speed = 0.0, spin = 0.0, reynolds = 0.0, spin_ratio = 0.0;
  double value = 0.0, sigma = 0.0, model = 0.0, z = 0.0;
  // Whether some free coefficient changes the model's value here: a row no
  // coefficient moves is out of the element model's reach.
  bool moved = true;
};

// How well the element model reproduces one curve (a flight entry's rows of
// one table, or its single rows, of one quantity), in plain sentences: the
// chi-square, the rows no coefficient moves, the runs of rows the fit
// misses by more than 3 sigma (static_fit.h).
struct StaticCurveFit {
  std::string flight, table, quantity, variable;
  int rows = 0, out_of_reach = 0, beyond_3_sigma = 0;
  double chi2 = 0.0, rms = 0.0;
  std::vector<std::string> findings;
};

// The classical (frontal-area) CD and CL of a fit, with sigmas
// (classical_estimate.h).
struct ClassicalEstimate {
  std::string object, flight;  // at the launch of `flight`
  double cd = 0.0, cl = 0.0;
  double cd_sigma = 0.0, cl_sigma = 0.0;  // formal (NaN when not determined)
  double reference_area = 0.0, speed = 0.0;
  bool mass_known = true;
  double mass = 0.0;  // kg, known or assumed
  // m / (CD A_ref) [kg/m^2] (infinite, sigma NaN, when cd is 0), and its
  // one-sided 95% lower bound m / ((CD + 1.645 sigma) A_ref) (formal sigma).
  double ballistic = 0.0, ballistic_sigma = 0.0, ballistic_lower_95 = 0.0;
};

struct FitResult {
  bool converged = false;
  std::string termination;  // Ceres' message
  // Solves that stopped at FitSettings::max_iterations before a later one
  // (a robust round, the polish's) went on from where they stopped.
  int capped_solves = 0;
  double cost = 0.0;
  int iterations = 0;
  long simulations = 0;
  long simulations_with_derivatives = 0;  // of those, with Jets (Jacobians)
  double seconds = 0.0;
  double seconds_solve = 0.0, seconds_identifiability = 0.0, seconds_covariance = 0.0;

  std::vector<FitParameter> parameters;  // the free ones, in covariance order
  // Block units. A large problem (above kLargeProblem free parameters)
  // holds the coefficients' rows and each flight's own block only (O(N)
  // memory, covariance_matrix.h); the other entries read NaN.
  CovarianceMatrix covariance, correlation;
  int rank = 0;
  double condition = 0.0;
  bool identifiable = true;
  std::vector<std::string> unidentifiable;  // plain sentences
  std::vector<std::string> no_effect;       // free parameters no residual depends on

  int observations = 0, free_parameters = 0, dof = 0;
  double chi2 = 0.0, chi2_reduced = 0.0, aic = 0.0, bic = 0.0;
  // sqrt(reduced chi-square) when it exceeds 1, else 1 (sigma_scaled).
  double sigma_scale = 1.0;
  MagnusLaw magnus_law = MagnusLaw::kPaper;
  std::string lift_sign;  // the scenarios' lift_sign, or "mixed"

  // Coefficient blocks: key -> (cd, cl, cm), or the ten lumped coefficients
  // of family "lumped" (CoefficientEntryName), and their sigmas (0 if fixed).
  std::map<std::string, std::vector<double>> coefficients, coefficient_sigmas;
  std::map<std::string, std::vector<bool>> coefficient_free;
  std::map<std::string, ElementFamily> coefficient_families;
  // Each block's entry names ("cd", "cm.a", "CL0"; ParameterBlock::names)
  // and its laws (inactive when its coefficients are constants).
  std::map<std::string, std::vector<std::string>> coefficient_names;
  std::map<std::string, CoefficientLaws> coefficient_laws;
  std::vector<FlightFitResiduals> flight_residuals;
  std::vector<SceneFactFitResidual> scene_facts;
  // The sandwich: computed, over how many flights, or why not; the
  // bootstrap: replicates asked for and failed.
  bool sandwich_computed = false;
  // The sandwich covariance over `parameters` in block units (NaN outside
  // the shared parameters; empty when not computed).
  CovarianceMatrix sandwich_covariance;
  int sandwich_clusters = 0;
  std::string sandwich_note;
  int bootstrap_replicates = 0, bootstrap_failed = 0;
  // The nuisance polish's rounds (empty unless asked for).
  std::vector<PolishRound> polish;
  std::vector<StaticFitResidual> static_rows;
  std::vector<StaticCurveFit> static_curves;
  std::vector<std::string> warnings, downweighted, notes;

  // Each flight's scenario with the fitted coefficients and launch.
  std::vector<Scenario> fitted_scenarios;
  std::vector<std::string> flight_names, flight_objects;
  // Every camera of the fit with its fitted values (named as in the file).
  std::vector<CameraModel> fitted_cameras;
  // Classical CD and CL with sigmas, per object (classical_estimate.h).
  std::vector<ClassicalEstimate> classical;

  nlohmann::json report;  // aerofit.fit/1
};

FitResult FitObservations(const std::vector<Observations>& observations,
                          const FitSettings& settings);

}  // namespace aerofit

#endif  // AEROFIT_FIT_FIT_H_
