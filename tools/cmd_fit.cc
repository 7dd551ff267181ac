// aerofit fit OBSERVATIONS.json... [--free cd,cl,cm,...] [--out fit.json] [--plot fit.png]
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/fit.h"
#include "aerofit/fit/fit_report.h"
#include "aerofit/fit/observations.h"
#include "aerofit/fit/per_flight.h"
#include "command.h"
#include "support/fit_options.h"
#include "support/fit_plot.h"
#include "support/observation_files.h"

namespace aerofit::cli {
namespace {

struct FitOptions {
  std::vector<std::string> files;
  std::vector<std::string> free;
  std::string out = "-";
  std::string plot;
  std::string magnus_law;
  bool per_object = false;
  std::string robust = "none";
  double robust_scale = 2.0;
  int max_iterations = 200;
  bool numeric = false;
  bool verbose = false;
  int bootstrap = 0;
  unsigned bootstrap_seed = 1;
  bool per_flight = false;
  std::string csv;
  int threads = 0;
  bool polish = false;
};

// --per-flight: every flight alone; the table to --out (JSON) and --csv.
int RunPerFlight(const FitOptions& o, const std::vector<Observations>& obs, const FitSettings& s) {
  if (o.bootstrap > 0) throw InputError("--bootstrap: not with --per-flight (one flight each)");
  if (!o.plot.empty()) throw InputError("--plot: not with --per-flight");
  if (o.per_object) throw InputError("--per-object: not with --per-flight (one block per flight)");
  const PerFlightResult r = FitEachFlight(obs, s, s.threads);
  std::cerr << r.summary;
  const bool any = std::any_of(r.flights.begin(), r.flights.end(),
                               [](const FlightFit& f) { return f.converged; });
  if (!any) {
    std::cerr << "aerofit fit: no flight's fit converged; no result written\n";
    return 1;
  }
  if (!o.csv.empty()) WriteFileAtomically(o.csv, r.csv);
  WriteFileAtomically(o.out, r.report.dump(2) + "\n");
  return 0;
}

int RunFit(const FitOptions& o) {
  std::vector<Observations> obs;
  for (const std::string& f : o.files) obs.push_back(ReadObservations(f));
  FitSettings s;
  s.free = SplitCommas(o.free);
  s.magnus_law = MagnusLawOption(o.magnus_law);
  s.sharing = o.per_object ? CoefficientSharing::kObject : CoefficientSharing::kFamily;
  if (!ParseRobustLoss(o.robust, &s.robust_loss)) {
    throw InputError("--robust " + o.robust + ": expected none, huber or cauchy");
  }
  s.robust_scale = o.robust_scale;
  s.max_iterations = o.max_iterations;
  s.differentiation = o.numeric ? Differentiation::kNumericCentral : Differentiation::kAutomatic;
  s.verbose = o.verbose;
  if (o.bootstrap < 0 || o.bootstrap > 100000) {
    throw InputError("--bootstrap " + std::to_string(o.bootstrap) +
                     ": expected a number of refits from 0 to 100000");
  }
  s.bootstrap = o.bootstrap;
  s.bootstrap_seed = o.bootstrap_seed;
  s.threads = ThreadsOption(o.threads);
  s.polish_nuisances = o.polish;
  if (o.per_flight) return RunPerFlight(o, obs, s);
  if (!o.csv.empty()) throw InputError("--csv: only with --per-flight (the per-flight table)");
  const FitResult r = FitObservations(obs, s);
  std::cerr << FitSummary(r);
  if (!r.converged) {
    std::cerr << "aerofit fit: the fit did not converge; no result written\n";
    return 1;
  }
  if (!o.plot.empty()) WriteFitPlot(o.plot, r, "aerofit fit: residuals per frame");
  WriteFileAtomically(o.out, r.report.dump(2) + "\n");
  return 0;
}

const bool fit_registered = RegisterCommand(
    {"fit", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<FitOptions>();
       sub->footer(
           "Examples:\n"
           "  aerofit fit datasets/paper/observations/balls.json --free cd,cm --out "
           "balls_fit.json\n"
           "  aerofit fit datasets/paper/observations/balls.json --magnus-law linear --out -\n"
           "--free takes cd, cl, cm (for every block), FAMILY.cd or OBJECT.cm, and launch\n"
           "names (speed, pitch_deg, heading_deg, aoa_deg, height, x0, y0, spin, t0, g, rho),\n"
           "optionally "
           "FLIGHT.speed; launch names given here replace each flight's free_launch.\n"
           "Camera quantities: camera.[NAME.]ENTRY with ENTRY focal, cx, cy, distance,\n"
           "yaw_deg, pitch_deg, roll_deg, x, height, size_bias_px (a constant the tracker\n"
           "adds to apparent sizes), or the groups pose, intrinsics, all (the geometry)\n"
           "(priors: the observations' camera_priors). Exactly what is named is free.");
       sub->add_option("observations", o->files, "Observation files (aerofit.observations/1)")
           ->required();
       sub->add_option("--free", o->free, "Free parameters, comma-separated");
       sub->add_option("--out", o->out, "Fit result JSON (- for stdout)");
       sub->add_option("--plot", o->plot,
                       "PNG of the pixel residuals per frame and the fitted image path");
       sub->add_option("--magnus-law", o->magnus_law, "paper or linear (default: the scenarios')");
       sub->add_flag("--per-object", o->per_object,
                     "Coefficients per object instead of per element family");
       sub->add_option("--robust", o->robust,
                       "Robust loss for single observations: none, huber, cauchy");
       sub->add_option("--robust-scale", o->robust_scale,
                       "Robust loss scale in sigmas (default 2)");
       sub->add_option("--max-iterations", o->max_iterations, "Solver iterations (default 200)");
       sub->add_flag("--numeric-diff", o->numeric,
                     "Central differences instead of autodiff (for comparison)");
       sub->add_flag("--verbose", o->verbose, "Print the solver's progress");
       sub->add_option("--bootstrap", o->bootstrap,
                       "Refit N resamplings of the flights (with replacement): the sigmas' "
                       "bootstrap beside the formal and the flight-clustered (sandwich) ones");
       sub->add_flag(
           "--per-flight", o->per_flight,
           "Fit every flight alone (own coefficients, its launch nuisances): a table "
           "of coefficients, classical CD/CL, Re and S per flight (aerofit.per_flight/1)");
       sub->add_option("--csv", o->csv, "With --per-flight: the table as CSV");
       sub->add_option("--threads", o->threads,
                       "Threads for independent fits (--per-flight, --bootstrap); 0: every core");
       sub->add_flag("--polish", o->polish,
                     "After the pooled solve, refit each flight's launch nuisances alone at the "
                     "shared values from several starts (where the solve left them, the given "
                     "launch, the measured spin), keep the best, and solve again until a round "
                     "gains nothing");
       sub->add_option("--bootstrap-seed", o->bootstrap_seed,
                       "Seed of the bootstrap's draws (default 1: a run is reproducible)");
       return [o] { return RunFit(*o); };
     }});

}  // namespace
}  // namespace aerofit::cli
