// Whole fits: a 2 s frisbee flight seen at 27 fps (54 world points; cd, cl,
// cm and 9 launch quantities free), autodiff against numeric differences,
// and the paper refit.
//   build/tools/aerofit_bench --benchmark_filter=Fit --benchmark_counters_tabular=true
// AEROFIT_BENCH_VERBOSE=1 prints Ceres' iterations; AEROFIT_BENCH_NOISE_FREE=1
// fits the track without its 5 mm noise (to see how the solver converges).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <ctime>
#include <random>

#include "aerofit/fit/fit.h"
#include "aerofit/fit/observations.h"
#include "cpu_clock.h"

namespace aerofit {
namespace {

Observations FrisbeeTrack() {
  Observations obs;
  obs.file = "benchmark";
  FlightObservations f;
  f.name = "throw";
  f.object = "frisbee";
  f.scenario = LoadScenario(std::string(AEROFIT_SOURCE_DIR) + "/datasets/paper/F2.json");
  f.scenario.coefficients.cm = 0.01;
  f.scenario.launch.height = 1.5;
  // The data: the true flight at 27 fps with 5 mm noise.
  Scenario truth = f.scenario;
  truth.options.event.kind = EventKind::kNone;
  truth.options.max_time = 2.01;
  std::vector<double> times;
  for (int k = 1; k <= 54; ++k) times.push_back(k / 27.0);
  truth.sample_times = times;
  const FlightResult<double> r = RunScenario(truth);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.005);
  for (std::size_t k = 0; k < times.size(); ++k) {
    PointObservation p;
    p.t = times[k];
    const double nf = std::getenv("AEROFIT_BENCH_NOISE_FREE") ? 0.0 : 1.0;
    p.position = r.samples[k].p_W + nf * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    p.sigma = 0.005;
    f.points.push_back(p);
  }
  f.free_launch = {"speed", "pitch_deg", "heading_deg", "aoa_deg", "height",
                   "x0",    "y0",        "spin_z",      "t0"};
  // Start 10% off.
  f.scenario.launch.speed *= 1.1;
  f.scenario.launch.pitch *= 0.9;
  f.scenario.launch.height *= 1.1;
  f.scenario.launch.spin *= 0.9;
  obs.flights.push_back(f);
  return obs;
}

// Seconds per double flight of `s` to the ground (its own integrator
// options), timed for about 0.3 s of CPU: the unit of a fit's cost (CPU
// time, so that the ratios hold while other processes share the cores).
double FlightSeconds(const Scenario& s) {
  const FlightModel<double> model = s.Model();
  long n = 0;
  const double t0 = ProcessCpuSeconds();
  double elapsed = 0.0;
  do {
    const FlightResult<double> r = SimulateFlight(model, s.launch, s.options);
    benchmark::DoNotOptimize(r.end.state.p_W);
    ++n;
    elapsed = (ProcessCpuSeconds() - t0);
  } while (elapsed < 0.3);
  return elapsed / static_cast<double>(n);
}

// Counters `flight_equivalents` (= fit time / one double flight of the
// track's scenario, F2 with cm 0.01 from 1.5 m, to the ground, timed in the
// same run) and `flight_equivalents_dopri5` (the same flight on the DOPRI5
// defaults of before issue 17).
void BM_FitFrisbeeTrack(benchmark::State& state, bool numeric) {
  const Observations obs = FrisbeeTrack();
  Scenario reference = LoadScenario(std::string(AEROFIT_SOURCE_DIR) + "/datasets/paper/F2.json");
  reference.coefficients.cm = 0.01;
  reference.launch.height = 1.5;
  Scenario reference_dopri5 = reference;
  reference_dopri5.options.integrator = IntegratorOptions::Dopri5();
  FitSettings s;
  s.differentiation = numeric ? Differentiation::kNumericCentral : Differentiation::kAutomatic;
  s.start_factor = 1.2;
  s.verbose = std::getenv("AEROFIT_BENCH_VERBOSE") != nullptr;
  FitResult r;
  const double t0 = ProcessCpuSeconds();
  for (auto _ : state) r = FitObservations({obs}, s);
  const double fit = (ProcessCpuSeconds() - t0) / static_cast<double>(state.iterations());
  state.counters["flight_equivalents"] = fit / FlightSeconds(reference);
  state.counters["flight_equivalents_dopri5"] = fit / FlightSeconds(reference_dopri5);
  state.counters["converged"] = r.converged;
  state.counters["iterations"] = r.iterations;
  state.counters["simulations"] = static_cast<double>(r.simulations);
  state.counters["with_jets"] = static_cast<double>(r.simulations_with_derivatives);
  state.counters["free"] = r.free_parameters;
  state.counters["chi2_reduced"] = r.chi2_reduced;
  state.counters["s_solve"] = r.seconds_solve;
  state.counters["condition"] = r.condition;
  state.counters["s_identifiability"] = r.seconds_identifiability;
  state.counters["s_covariance"] = r.seconds_covariance;
}
BENCHMARK_CAPTURE(BM_FitFrisbeeTrack, autodiff, false)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_FitFrisbeeTrack, numeric, true)->Iterations(1)->Unit(benchmark::kSecond);

void BM_FitPaper(benchmark::State& state) {
  const std::string dir = std::string(AEROFIT_SOURCE_DIR) + "/datasets/paper/observations/";
  const Observations balls = LoadObservations(dir + "balls.json");
  const Observations frisbee = LoadObservations(dir + "frisbee.json");
  long sims = 0;
  Scenario reference = LoadScenario(std::string(AEROFIT_SOURCE_DIR) + "/datasets/paper/F2.json");
  const double t0 = ProcessCpuSeconds();
  for (auto _ : state) {
    const FitResult a = FitObservations({balls}, FitSettings{});
    const FitResult b = FitObservations({frisbee}, FitSettings{});
    sims = a.simulations + b.simulations;
    state.counters["iterations_balls"] = a.iterations;
    state.counters["iterations_frisbee"] = b.iterations;
  }
  const double fit = (ProcessCpuSeconds() - t0) / static_cast<double>(state.iterations());
  state.counters["simulations"] = static_cast<double>(sims);
  state.counters["flight_equivalents"] = fit / FlightSeconds(reference);
  reference.options.integrator = IntegratorOptions::Dopri5();
  state.counters["flight_equivalents_dopri5"] = fit / FlightSeconds(reference);
}
BENCHMARK(BM_FitPaper)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace aerofit
