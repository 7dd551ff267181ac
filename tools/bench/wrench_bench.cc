// Element evaluations per second of the wrench, and whole flights.
//   build/tools/aerofit_bench --benchmark_filter='Wrench|Flight|ElementLoop'
//   --benchmark_counters_tabular=true
// Reported counter `elements/s`: element evaluations (one element's drag,
// and lift for prism cells, with derivatives for Jets) per second, one core.
// BM_ElementLoopRatios times the library against a plain reference loop in
// the same run (docs/PERFORMANCE.md, "The element loop").
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "../../core/src/target_clones.h"
#include "aerofit/core/flight.h"
#include "aerofit/core/scenario.h"
#include "cpu_clock.h"

namespace aerofit {
namespace {

// The reference element loop (issue 17 item 2): the drag and lift sums of
// element_loops.h written as one plain structure-of-arrays loop, with no
// tests for degenerate flow (a face-on cell, u = 0 or u parallel to c would
// give NaN here; the disc's cells in these states have none). It is compiled
// the way the library's loops are: the same target clones (AVX-512, AVX2,
// baseline, picked at run time) and the flags core/CMakeLists.txt gives
// element_loops.cc (-fassociative-math -fno-signed-zeros
// -fno-trapping-math, here by pragma), on top of this binary's own.
#pragma GCC push_options
#pragma GCC optimize("associative-math", "no-signed-zeros", "no-trapping-math")

struct ReferenceCells {
  std::vector<double> cx, cy, cz, A, Nx, Ny, Nz;
};

// sums: drag_u, drag_cu, lift_n, lift_cn (3 each), as ElementSums.
// kCellAverage: the cell-average weight x (3 - x^2)/2 inside the band
// |n_up| < D (element_loops.h, LiftStraddleWidth2, computed the same way);
// otherwise the plain sign of n_up.
template <bool kCellAverage>
inline void ReferenceLoop(const ReferenceCells& m, const double* U, const double* w,
                          const double* up, double* sums) {
  const double* cx = m.cx.data();
  const double* cy = m.cy.data();
  const double* cz = m.cz.data();
  const double* A = m.A.data();
  const double* Nx = m.Nx.data();
  const double* Ny = m.Ny.data();
  const double* Nz = m.Nz.data();
  const int n = static_cast<int>(m.A.size());
  const double up_w = up[0] * w[0] + up[1] * w[1] + up[2] * w[2];
  const double a0 = up[1] * U[2] - up[2] * U[1];
  const double a1 = up[2] * U[0] - up[0] * U[2];
  const double a2 = up[0] * U[1] - up[1] * U[0];
  double du0 = 0, du1 = 0, du2 = 0, dc0 = 0, dc1 = 0, dc2 = 0;
  double ln0 = 0, ln1 = 0, ln2 = 0, lc0 = 0, lc1 = 0, lc2 = 0;
  for (int e = 0; e < n; ++e) {
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    const double ux = U[0] + (w[1] * c2 - w[2] * c1);
    const double uy = U[1] + (w[2] * c0 - w[0] * c2);
    const double uz = U[2] + (w[0] * c1 - w[1] * c0);
    const double s2 = ux * ux + uy * uy + uz * uz;
    const double kd = A[e] * std::sqrt(s2);
    du0 += kd * ux;
    du1 += kd * uy;
    du2 += kd * uz;
    dc0 += kd * (c1 * uz - c2 * uy);
    dc1 += kd * (c2 * ux - c0 * uz);
    dc2 += kd * (c0 * uy - c1 * ux);
    const double nx = uy * c2 - uz * c1;
    const double ny = uz * c0 - ux * c2;
    const double nz = ux * c1 - uy * c0;
    const double n2 = nx * nx + ny * ny + nz * nz;
    const double n_up = nx * up[0] + ny * up[1] + nz * up[2];
    double sign = n_up < 0 ? -1.0 : 1.0;
    if constexpr (kCellAverage) {
      const double up_c = up[0] * c0 + up[1] * c1 + up[2] * c2;
      const double w_c = w[0] * c0 + w[1] * c1 + w[2] * c2;
      double g0 = a0 + w[0] * up_c + up[0] * w_c - 2.0 * up_w * c0;
      double g1 = a1 + w[1] * up_c + up[1] * w_c - 2.0 * up_w * c1;
      double g2 = a2 + w[2] * up_c + up[2] * w_c - 2.0 * up_w * c2;
      const double gN = g0 * Nx[e] + g1 * Ny[e] + g2 * Nz[e];
      g0 -= gN * Nx[e];
      g1 -= gN * Ny[e];
      g2 -= gN * Nz[e];
      const double D2 = 0.25 * A[e] * (g0 * g0 + g1 * g1 + g2 * g2);
      const bool inside = n_up * n_up < D2;
      const double x = n_up / std::sqrt(inside ? D2 : 1.0);
      sign = inside ? 0.5 * x * (3.0 - x * x) : sign;
    }
    const double kl = A[e] * s2 * sign / std::sqrt(n2);
    ln0 += kl * nx;
    ln1 += kl * ny;
    ln2 += kl * nz;
    lc0 += kl * (c1 * nz - c2 * ny);
    lc1 += kl * (c2 * nx - c0 * nz);
    lc2 += kl * (c0 * ny - c1 * nx);
  }
  const double out[12] = {du0, du1, du2, dc0, dc1, dc2, ln0, ln1, ln2, lc0, lc1, lc2};
  std::copy(out, out + 12, sums);
}

AEROFIT_TARGET_CLONES_FLATTEN
void ReferenceCellAverage(const ReferenceCells& m, const double* U, const double* w,
                          const double* up, double* sums) {
  ReferenceLoop<true>(m, U, w, up, sums);
}
AEROFIT_TARGET_CLONES_FLATTEN
void ReferencePlainSign(const ReferenceCells& m, const double* U, const double* w, const double* up,
                        double* sums) {
  ReferenceLoop<false>(m, U, w, up, sums);
}
#pragma GCC pop_options

const Scenario& PaperScenario(const std::string& id) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(id);
  if (it == cache.end()) {
    it = cache
             .emplace(id, LoadScenario(std::string(AEROFIT_SOURCE_DIR) + "/datasets/paper/" + id +
                                       ".json"))
             .first;
  }
  return it->second;
}

template <typename T>
T Seed(double value, int index) {
  if constexpr (std::is_same_v<T, double>) {
    return value;
  } else {
    T x(value);
    if (index < T::DIMENSION) x.v[index] = 1.0;
    return x;
  }
}

// The wrench at the scenario's launch state, spin raised by 1 rad/s; Jets
// carry derivatives with respect to cd, v_x and w_z.
template <typename T>
struct WrenchCase {
  explicit WrenchCase(const Scenario& s) {
    model.body = &s.body;
    model.coefficients = s.coefficients.cast<T>();
    model.coefficients.cd = Seed<T>(s.coefficients.cd, 0);
    model.air = s.air.cast<T>();
    model.gravity = s.gravity.cast<T>();
    const RigidBodyState<double> s0 = InitialState(s.launch);
    v = s0.v_W.cast<T>();
    v[0] = Seed<T>(s0.v_W[0], 1);
    w = s0.w_B.cast<T>();
    w[2] = Seed<T>(s0.w_B[2] + 1.0, 2);
    R = s0.R_WB().cast<T>();
  }
  void Run() {
    ComputeWrench(model, v, R, w, &force, &moment);
    benchmark::DoNotOptimize(force);
    benchmark::DoNotOptimize(moment);
  }
  FlightModel<T> model;
  Vec3<T> v, w, force, moment;
  Mat3<T> R;
};

template <typename T>
void BM_Wrench(benchmark::State& state, const std::string& id) {
  const Scenario& s = PaperScenario(id);
  WrenchCase<T> c(s);
  for (auto _ : state) c.Run();
  state.counters["elements/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * s.body.mesh.size(), benchmark::Counter::kIsRate);
}

using Jet3 = ceres::Jet<double, 3>;
using Jet12 = ceres::Jet<double, 12>;
void BM_WrenchDouble(benchmark::State& st, std::string id) { BM_Wrench<double>(st, id); }
void BM_WrenchJet3(benchmark::State& st, std::string id) { BM_Wrench<Jet3>(st, id); }
void BM_WrenchJet12(benchmark::State& st, std::string id) { BM_Wrench<Jet12>(st, id); }
BENCHMARK_CAPTURE(BM_WrenchDouble, disc_1056, std::string("F1"));
BENCHMARK_CAPTURE(BM_WrenchJet3, disc_1056, std::string("F1"));
BENCHMARK_CAPTURE(BM_WrenchJet12, disc_1056, std::string("F1"));
BENCHMARK_CAPTURE(BM_WrenchDouble, rugby_2112, std::string("R2"));
BENCHMARK_CAPTURE(BM_WrenchJet3, rugby_2112, std::string("R2"));
BENCHMARK_CAPTURE(BM_WrenchJet12, rugby_2112, std::string("R2"));

// The library's element loop against the reference loop, interleaved in
// batches so that both see the same load; each kernel's fastest batch
// counts. Counters: elements/s of each, and
//   loop/ref     AccumulateElementsDouble (cell-average sign) / reference
//                with the cell-average weight (the same physics),
//   loop/plain   the same against the reference with the plain sign,
//   wrench/ref   the whole double ComputeWrench / the cell-average reference,
//   jet3/double  the Jet<3> wrench's time / the double wrench's time,
//   ref_diff     the largest |reference - library| over the 12 sums,
//                relative to each sum's group (drag_u, ...) norm.
void BM_ElementLoopRatios(benchmark::State& state, const std::string& id) {
  const Scenario& s = PaperScenario(id);
  const ElementMesh& mesh = s.body.mesh;
  ReferenceCells cells{mesh.cx, mesh.cy, mesh.cz, mesh.area, mesh.nx, mesh.ny, mesh.nz};
  WrenchCase<double> wd(s);
  WrenchCase<Jet3> wj(s);
  // The loop's inputs as ComputeWrench forms them.
  const Vec3<double> U = wd.R.transpose() * (wd.v - wd.model.air.wind);
  const Vec3<double> w = wd.w;
  const Vec3<double> up = wd.R.row(2).transpose();
  const bool with_lift = mesh.family == ElementFamily::kPrism;
  double ref[12], plain[12];
  ElementSums<double> lib;
  auto run_library = [&] {
    lib = ElementSums<double>();
    AccumulateElementsDouble(mesh, U, w, up, with_lift, LiftSign::kCellAverage, &lib);
    benchmark::DoNotOptimize(lib);
  };
  auto run_reference = [&] {
    ReferenceCellAverage(cells, U.data(), w.data(), up.data(), ref);
    benchmark::DoNotOptimize(ref);
  };
  auto run_plain = [&] {
    ReferencePlainSign(cells, U.data(), w.data(), up.data(), plain);
    benchmark::DoNotOptimize(plain);
  };
  using Clock = std::chrono::steady_clock;
  constexpr int kBatch = 16;
  constexpr int kKernels = 5;
  double best[kKernels];
  std::fill(best, best + kKernels, 1e300);
  auto time_batch = [&](int k, auto&& kernel) {
    const auto t0 = Clock::now();
    for (int i = 0; i < kBatch; ++i) kernel();
    best[k] = std::min(best[k], std::chrono::duration<double>(Clock::now() - t0).count() / kBatch);
  };
  for (auto _ : state) {
    time_batch(0, run_library);
    time_batch(1, run_reference);
    time_batch(2, run_plain);
    time_batch(3, [&] { wd.Run(); });
    time_batch(4, [&] { wj.Run(); });
  }
  const double cells_n = static_cast<double>(mesh.size());
  state.counters["lib_el/s"] = cells_n / best[0];
  state.counters["ref_el/s"] = cells_n / best[1];
  state.counters["plain_el/s"] = cells_n / best[2];
  state.counters["loop/ref"] = best[1] / best[0];
  state.counters["loop/plain"] = best[2] / best[0];
  state.counters["wrench/ref"] = best[1] / best[3];
  state.counters["jet3/double"] = best[4] / best[3];
  const Vec3<double>* lib_sums[4] = {&lib.drag_u, &lib.drag_cu, &lib.lift_n, &lib.lift_cn};
  double diff = 0.0;
  for (int g = 0; g < 4; ++g) {
    const Vec3<double> r(ref[3 * g], ref[3 * g + 1], ref[3 * g + 2]);
    diff = std::max(diff, (r - *lib_sums[g]).norm() / std::max(r.norm(), 1e-300));
  }
  state.counters["ref_diff"] = diff;
}
BENCHMARK_CAPTURE(BM_ElementLoopRatios, disc_1056, std::string("F1"))->MinTime(1.0);

// The landing of a converged flight (DOP853 at 1e-11, about 50 000
// evaluations for F1): what a flight's landing error is measured against.
const Vec3<double>& ConvergedLanding(const std::string& id) {
  static std::map<std::string, Vec3<double>> cache;
  auto it = cache.find(id);
  if (it == cache.end()) {
    Scenario s = PaperScenario(id);
    s.options.integrator.method = IntegratorMethod::kDormandPrince853;
    s.options.integrator.tolerance = s.options.integrator.rtol = 1e-11;
    it = cache.emplace(id, RunScenario(s).end.state.p_W).first;
  }
  return it->second;
}

// Seconds per wrench at the launch state, timed for about `seconds`.
template <typename T>
double WrenchSeconds(const FlightModel<T>& model, const LaunchConditions<T>& launch,
                     double seconds) {
  const RigidBodyState<T> s0 = InitialState(launch);
  const Mat3<T> R = s0.R_WB();
  Vec3<T> force, moment;
  long n = 0;
  const double t0 = ProcessCpuSeconds();
  double elapsed = 0.0;
  do {
    for (int i = 0; i < 64; ++i) {
      ComputeWrench(model, s0.v_W, R, s0.w_B, &force, &moment);
      benchmark::DoNotOptimize(force);
      benchmark::DoNotOptimize(moment);
    }
    n += 64;
    elapsed = (ProcessCpuSeconds() - t0);
  } while (elapsed < seconds);
  return elapsed / static_cast<double>(n);
}

// A whole double flight. Counters: evaluations and steps, the landing's
// distance from the converged landing [m], and `vs_wrenches` = the flight's
// time / (evaluations x one wrench's time), the wrench timed in the same run:
// 1 would be a flight that costs nothing beside its physics.
void BM_Flight(benchmark::State& state, const std::string& id, IntegratorMethod method) {
  Scenario s = PaperScenario(id);
  if (method == IntegratorMethod::kDormandPrince5)
    s.options.integrator = IntegratorOptions::Dopri5();
  const Vec3<double> converged = ConvergedLanding(id);
  const FlightModel<double> model = s.Model();
  FlightResult<double> r;
  const double t0 = ProcessCpuSeconds();
  for (auto _ : state) {
    r = SimulateFlight(model, s.launch, s.options);
    benchmark::DoNotOptimize(r.end.state.p_W);
  }
  const double flight = (ProcessCpuSeconds() - t0) / static_cast<double>(state.iterations());
  const double wrench = WrenchSeconds(model, s.launch, 0.2);
  state.counters["evaluations"] = r.stats.evaluations;
  state.counters["steps"] = r.stats.steps;
  state.counters["landing_error_m"] = (r.end.state.p_W - converged).norm();
  state.counters["vs_wrenches"] = flight / (r.stats.evaluations * wrench);
}
BENCHMARK_CAPTURE(BM_Flight, F1, std::string("F1"), IntegratorMethod::kDormandPrince853)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, F1_dopri5, std::string("F1"), IntegratorMethod::kDormandPrince5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, F2, std::string("F2"), IntegratorMethod::kDormandPrince853)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, F2_dopri5, std::string("F2"), IntegratorMethod::kDormandPrince5)
    ->Unit(benchmark::kMillisecond);

// The same flight with Jet<12> (cd and the launch speed seeded); the same
// counters against a Jet<12> wrench.
void BM_FlightJet12(benchmark::State& state, const std::string& id, IntegratorMethod method) {
  Scenario s = PaperScenario(id);
  if (method == IntegratorMethod::kDormandPrince5)
    s.options.integrator = IntegratorOptions::Dopri5();
  FlightModel<Jet12> model;
  model.body = &s.body;
  model.coefficients = s.coefficients.cast<Jet12>();
  model.coefficients.cd.v[0] = 1.0;
  model.air = s.air.cast<Jet12>();
  model.gravity = s.gravity.cast<Jet12>();
  LaunchConditions<Jet12> launch = s.launch.cast<Jet12>();
  launch.speed.v[1] = 1.0;
  FlightResult<Jet12> r;
  const double t0 = ProcessCpuSeconds();
  for (auto _ : state) {
    r = SimulateFlight(model, launch, s.options);
    benchmark::DoNotOptimize(r.end.state.p_W);
  }
  const double flight = (ProcessCpuSeconds() - t0) / static_cast<double>(state.iterations());
  const double wrench = WrenchSeconds(model, launch, 0.2);
  state.counters["evaluations"] = r.stats.evaluations;
  state.counters["steps"] = r.stats.steps;
  state.counters["vs_wrenches"] = flight / (r.stats.evaluations * wrench);
}
BENCHMARK_CAPTURE(BM_FlightJet12, F1, std::string("F1"), IntegratorMethod::kDormandPrince853)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FlightJet12, F1_dopri5, std::string("F1"), IntegratorMethod::kDormandPrince5)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace aerofit
