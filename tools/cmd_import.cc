// aerofit import spindoe|statcast|tracker PATH [--out observations.json]
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "aerofit/core/atomic_file.h"
#include "aerofit/core/error.h"
#include "aerofit/fit/measurement_import.h"
#include "command.h"

namespace aerofit::cli {
namespace {

struct ImportOptions {
  std::string kind, path, out = "-";
  SpinDoeImportOptions spindoe;
  StatcastImportOptions statcast;
  TrackerImportOptions tracker;
  std::string pitch_types;
  double mass = 0.0, radius = 0.0, sigma = 0.0;
  double rho = 0.0;
  int n_lat = 0, n_lon = 0;
  std::string magnus_law, spin, segments;
  // The measured spin's error (--spin prior), each where given (else the
  // reader's default).
  std::optional<double> spin_relative_sigma, spin_angle_sigma_deg, gyro_sigma_deg;
  double spin_relative_value = 0.0, spin_angle_value = 0.0, gyro_value = 0.0;  // as parsed
  int max_flights = 0;
};

bool SpinErrorGiven(const ImportOptions& o) {
  return o.spin_relative_sigma || o.spin_angle_sigma_deg || o.gyro_sigma_deg;
}

// --spin fixed|prior and the measured spin's error, for SpinDOE and Statcast:
// the error flags only with --spin prior, each value checked (CheckSpinError
// names the flag).
void ApplySpin(const ImportOptions& o, MeasuredSpin* spin, SpinError* e) {
  if (o.spin == "prior") {
    *spin = MeasuredSpin::kPrior;
  } else if (!o.spin.empty() && o.spin != "fixed") {
    throw InputError("--spin " + o.spin + ": expected fixed or prior");
  }
  if (!SpinErrorGiven(o)) return;
  if (*spin != MeasuredSpin::kPrior) {
    throw InputError(
        "--spin-relative-sigma, --spin-angle-sigma-deg, --gyro-sigma-deg: the error of the "
        "measured spin, only with --spin prior");
  }
  if (o.spin_relative_sigma) e->relative_sigma = *o.spin_relative_sigma;
  if (o.spin_angle_sigma_deg) e->angle_sigma_deg = *o.spin_angle_sigma_deg;
  if (o.gyro_sigma_deg) e->gyro_sigma_deg = *o.gyro_sigma_deg;
  CheckSpinError(*e);
}

void ApplyBall(const ImportOptions& o, BallImportOptions* b) {
  if (o.rho != 0.0) {
    if (!(o.rho > 0.0 && o.rho < 100.0)) throw InputError("--rho: expected 0 < rho < 100 kg/m^3");
    b->rho = o.rho;
  }
  if (o.n_lat != 0 || o.n_lon != 0) {
    if (o.n_lat < 2 || o.n_lon < 3 || o.n_lat > 400 || o.n_lon > 400) {
      throw InputError("--n-lat/--n-lon: expected 2..400 and 3..400");
    }
    b->n_lat = o.n_lat;
    b->n_lon = o.n_lon;
  }
  if (!o.magnus_law.empty() && !ParseMagnusLaw(o.magnus_law, &b->magnus_law)) {
    throw InputError("--magnus-law " + o.magnus_law + ": expected paper or linear");
  }
}

int RunImport(ImportOptions& o) {
  if (o.mass < 0 || o.radius < 0 || o.sigma < 0) {
    throw InputError("--mass, --radius and --sigma must be positive");
  }
  if (o.max_flights < 0) throw InputError("--max-flights: expected a count >= 0");
  ImportedObservations r;
  if (o.kind == "spindoe") {
    ApplyBall(o, &o.spindoe.ball);
    ApplySpin(o, &o.spindoe.spin, &o.spindoe.spin_error);
    if (o.segments == "all") {
      o.spindoe.segments = Segments::kAll;
    } else if (!o.segments.empty() && o.segments != "first") {
      throw InputError("--segments " + o.segments + ": expected first or all");
    }
    if (o.mass > 0) o.spindoe.mass = o.mass;
    if (o.radius > 0) o.spindoe.radius = o.radius;
    o.spindoe.sigma = o.sigma;
    o.spindoe.max_flights = o.max_flights;
    if (!(o.spindoe.max_spin > 0)) throw InputError("--max-spin: expected > 0 rad/s");
    r = ImportSpinDoe(o.path, o.spindoe);
  } else if (o.kind == "statcast") {
    ApplyBall(o, &o.statcast.ball);
    ApplySpin(o, &o.statcast.spin, &o.statcast.spin_error);
    // A density given is the density of every pitch, whatever the park.
    if (o.rho != 0.0) o.statcast.park_air = false;
    if (o.mass > 0) o.statcast.mass = o.mass;
    if (o.radius > 0) o.statcast.radius = o.radius;
    if (o.sigma > 0) o.statcast.sigma = o.sigma;
    o.statcast.max_pitches = o.max_flights;
    std::stringstream ss(o.pitch_types);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (!item.empty()) o.statcast.pitch_types.push_back(item);
    }
    r = ImportStatcast(o.path, o.statcast);
  } else if (o.kind == "tracker") {
    ApplyBall(o, &o.tracker.ball);
    if (!o.spin.empty() || SpinErrorGiven(o)) {
      throw InputError(
          "--spin and the spin's error: spindoe and statcast only (Tracker "
          "measures no spin)");
    }
    if (o.mass > 0) o.tracker.mass = o.mass;
    if (o.radius > 0) o.tracker.radius = o.radius;
    o.tracker.sigma = o.sigma;
    r = ImportTracker(o.path, o.tracker);
  } else {
    throw InputError("import " + o.kind + ": expected spindoe, statcast or tracker");
  }
  std::cerr << "aerofit import " << o.kind << ": " << r.flights << " flights, " << r.points
            << " points\n";
  for (const std::string& n : r.notes) std::cerr << "  " << n << "\n";
  WriteFileAtomically(o.out, r.observations.dump(1) + "\n");
  return 0;
}

const bool import_registered = RegisterCommand(
    {"import", [](CLI::App* sub) -> std::function<int()> {
       auto o = std::make_shared<ImportOptions>();
       sub->footer(
           "Examples (on the excerpts shipped for the tests; the real files are in\n"
           "../shared/datasets/real when you have them):\n"
           "  aerofit import tracker tests/data/real_layout/tracker --out /tmp/drops.json\n"
           "  aerofit import spindoe tests/data/real_layout/spindoe --spin prior --out "
           "/tmp/spindoe.json\n"
           "  aerofit import statcast tests/data/real_layout/statcast_excerpt.csv --pitch-types FF "
           "--out /tmp/pitches.json\n"
           "  aerofit import statcast tests/data/real_layout/statcast_excerpt.csv --spin prior "
           "--spin-angle-sigma-deg 8 --out /tmp/pitches_spin.json\n"
           "Then: aerofit fit /tmp/drops.json --free cd --per-object --out /tmp/drops_fit.json\n"
           "What each reader assumes (ball sizes, air, noise, spin) is written into the\n"
           "file's notes and explained in docs/REAL_DATA.md.");
       sub->add_option("kind", o->kind, "spindoe, statcast or tracker")->required();
       sub->add_option("path", o->path,
                       "The data: SpinDOE folder, Statcast CSV, Tracker table or folder")
           ->required();
       sub->add_option("--out", o->out, "Observations JSON (- for stdout)");
       sub->add_option("--max-flights", o->max_flights, "Keep only the first N flights (0: all)");
       sub->add_option("--sigma", o->sigma,
                       "Point sigma [m] (default: estimated, or 0.0127 for Statcast)");
       sub->add_option("--mass", o->mass, "Ball mass [kg] (default: per reader)");
       sub->add_option("--radius", o->radius, "Ball radius [m] (default: per reader)");
       sub->add_option("--rho", o->rho,
                       "Air density [kg/m^3] of every flight (default 1.2; statcast: the "
                       "home team's park elevation in the standard atmosphere when the export "
                       "has home_team, and --rho overrides it)");
       sub->add_option("--n-lat", o->n_lat, "Sphere patches in latitude (default 16)");
       sub->add_option("--n-lon", o->n_lon, "Sphere patches in longitude (default 24)");
       sub->add_option("--magnus-law", o->magnus_law, "paper (default) or linear");
       sub->add_option("--spin", o->spin,
                       "spindoe, statcast: the measured spin fixed (default), or free with "
                       "its error as a prior (spin_prior)");
       auto* relative =
           sub->add_option("--spin-relative-sigma", o->spin_relative_value,
                           "with --spin prior: sigma of |w| / |w_m| (spindoe 0.01, statcast 0.05)");
       auto* angle =
           sub->add_option("--spin-angle-sigma-deg", o->spin_angle_value,
                           "with --spin prior: sigma of the axis across the flight [deg] (spindoe "
                           "2.4, statcast 5)");
       auto* gyro =
           sub->add_option("--gyro-sigma-deg", o->gyro_value,
                           "with --spin prior: sigma of the axis's tilt towards the flight, the "
                           "gyro part [deg] (spindoe 2.4, statcast 30)");
       sub->add_option("--segments", o->segments, "spindoe: first (default) or all");
       sub->add_option("--max-spin", o->spindoe.max_spin,
                       "spindoe: suspect above this |w| [rad/s] (600)");
       sub->add_option("--pitch-types", o->pitch_types, "statcast: e.g. FF,SI (default: all)");
       sub->add_option("--points", o->statcast.points, "statcast: points per pitch (12)");
       sub->add_option("--object", o->tracker.object,
                       "tracker: object name (default from the file)");
       return [o, relative, angle, gyro] {
         if (relative->count()) o->spin_relative_sigma = o->spin_relative_value;
         if (angle->count()) o->spin_angle_sigma_deg = o->spin_angle_value;
         if (gyro->count()) o->gyro_sigma_deg = o->gyro_value;
         return RunImport(*o);
       };
     }});

}  // namespace
}  // namespace aerofit::cli
