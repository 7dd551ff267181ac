// aerofit plan: one design point (the example datasets/plan/ball_side.json:
// one throw, a 60 fps side camera, 73 frames, cd, cm, speed and pitch
// free) and a sweep of 20 frame rates (15 to 120 fps), each against a
// reference measured in the same iterations: one double simulation of the
// design's flight (its scenario, to the ground). `ratio` is the plan's time
// over the reference's: what a plan costs in flights.
//   build/tools/aerofit_bench --benchmark_filter=Plan
#include <benchmark/benchmark.h>

#include <chrono>

#include "aerofit/fit/design.h"
#include "aerofit/fit/design_sweep.h"
#include "aerofit/fit/plan.h"

namespace aerofit {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

Design Example() {
  return LoadDesign(std::string(AEROFIT_SOURCE_DIR) + "/datasets/plan/ball_side.json");
}

// One flight of the design's scenario in doubles.
double Reference(const Design& d) {
  const auto t0 = Clock::now();
  const FlightResult<double> r =
      SimulateFlight(d.scenario.Model(), d.launches.front(), d.scenario.options);
  benchmark::DoNotOptimize(r.end.state.p_W);
  return Seconds(t0, Clock::now());
}

void BM_PlanDesignPoint(benchmark::State& state) {
  const Design d = Example();
  double plan_s = 0.0, reference_s = 0.0;
  double sigma = 0.0;
  for (auto _ : state) {
    reference_s += Reference(d);
    const auto t0 = Clock::now();
    const PlanResult p = PlanDesign(d);
    plan_s += Seconds(t0, Clock::now());
    sigma = p.parameters.front().sigma;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["plan_s"] = plan_s / n;
  state.counters["reference_s"] = reference_s / n;
  state.counters["ratio"] = plan_s / reference_s;
  state.counters["cd_sigma"] = sigma;
}
BENCHMARK(BM_PlanDesignPoint)->Unit(benchmark::kMillisecond);

void BM_PlanSweep20(benchmark::State& state) {
  const Design d = Example();
  const DesignSweep sweep = ParseDesignSweep("fps=15:120:20");
  double plan_s = 0.0, reference_s = 0.0;
  for (auto _ : state) {
    reference_s += Reference(d);
    const auto t0 = Clock::now();
    for (double v : sweep.values) {
      const PlanResult p = PlanDesign(SweptDesign(d, sweep.quantity, v));
      benchmark::DoNotOptimize(p.parameters.front().sigma);
    }
    plan_s += Seconds(t0, Clock::now());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sweep_s"] = plan_s / n;
  state.counters["reference_s"] = reference_s / n;
  state.counters["ratio"] = plan_s / reference_s;
  state.counters["points"] = static_cast<double>(sweep.values.size());
}
BENCHMARK(BM_PlanSweep20)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerofit
