// The element loop: the Jets' fast path (double values plus a hand-derived
// Jacobian) against the generic loop run on Jets, and against finite
// differences.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "aerofit/core/wrench.h"
#include "test_util.h"

namespace aerofit {
namespace {

using Jet = ceres::Jet<double, 6>;

void CompareFastAndGeneric(const Scenario& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vec3<Jet> U, w, up;
    for (int i = 0; i < 3; ++i) {
      U[i] = Jet(8.0 * g(rng), i);
      w[i] = Jet(40.0 * g(rng), 3 + i);
    }
    Vec3<double> upd(0.1 * g(rng), 0.1 * g(rng), 1.0);
    upd.normalize();
    for (int i = 0; i < 3; ++i) up[i] = Jet(upd[i]);
    ElementSums<Jet> fast, generic;
    ElementSumsFor(s.body.mesh, U, w, up, &fast);
    AccumulateElements(s.body.mesh, U, w, up,
                       s.body.family() == ElementFamily::kPrism, &generic);
    const Vec3<Jet>* a[4] = {&fast.drag_u, &fast.drag_cu, &fast.lift_n, &fast.lift_cn};
    const Vec3<Jet>* b[4] = {&generic.drag_u, &generic.drag_cu, &generic.lift_n,
                             &generic.lift_cn};
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < 3; ++i) {
        const Jet& x = (*a[k])[i];
        const Jet& y = (*b[k])[i];
        const double scale = std::abs(y.a) + y.v.norm() + 1e-12;
        ASSERT_NEAR(x.a, y.a, 1e-11 * scale) << "sum " << k << " comp " << i;
        for (int d = 0; d < 6; ++d) {
          ASSERT_NEAR(x.v[d], y.v[d], 1e-10 * scale)
              << "sum " << k << " comp " << i << " derivative " << d;
        }
      }
    }
  }
}

TEST(Wrench, JetFastPathEqualsGenericLoopForDiscCells) {
  CompareFastAndGeneric(testing::ScenarioFromJson(R"({
    "format": "aerofit.scenario/1",
    "body": {"kind": "disc", "radius": 0.13, "thickness": 0.025, "mass": 0.038},
    "coefficients": {"cd": 0.03, "cl": 0.085},
    "launch": {"speed": 7, "pitch_deg": 11, "height": 1}})"), 1);
}

TEST(Wrench, JetFastPathEqualsGenericLoopForSurfacePatches) {
  CompareFastAndGeneric(testing::ScenarioFromJson(R"({
    "format": "aerofit.scenario/1",
    "body": {"kind": "superellipsoid", "a": 0.145, "b": 0.0955, "c": 0.0955,
             "n_lat": 12, "n_lon": 16, "mass": 0.43},
    "coefficients": {"cd": 0.1, "cm": 0.31},
    "launch": {"speed": 20, "pitch_deg": 30, "height": 0}})"), 2);
}

TEST(Wrench, DoubleLoopMatchesCentralDifferencesOfItself) {
  // The generic double loop is smooth away from lift flips: a sanity check of
  // the Jacobian against central differences.
  const Scenario s = testing::ScenarioFromJson(R"({
    "format": "aerofit.scenario/1",
    "body": {"kind": "disc", "radius": 0.13, "thickness": 0.025, "mass": 0.038,
             "rings": 6, "sectors": 12},
    "coefficients": {"cd": 0.03, "cl": 0.085},
    "launch": {"speed": 7, "pitch_deg": 11, "height": 1}})");
  const Vec3<double> U(7.0, 0.5, -1.2), w(0.3, -0.2, 50.0), up(0, 0, 1);
  ElementSums<double> sd;
  ElementJacobian J;
  AccumulateElementsJacobian(s.body.mesh, U, w, up, true, &sd, &J);
  auto sums = [&](const Vec3<double>& u, const Vec3<double>& ww) {
    ElementSums<double> r;
    AccumulateElements(s.body.mesh, u, ww, up, true, &r);
    Eigen::Matrix<double, 12, 1> out;
    out << r.drag_u, r.drag_cu, r.lift_n, r.lift_cn;
    return out;
  };
  for (int c = 0; c < 6; ++c) {
    const double h = 1e-6;
    Vec3<double> Up = U, Um = U, wp = w, wm = w;
    if (c < 3) {
      Up[c] += h;
      Um[c] -= h;
    } else {
      wp[c - 3] += h;
      wm[c - 3] -= h;
    }
    const Eigen::Matrix<double, 12, 1> fd = (sums(Up, wp) - sums(Um, wm)) / (2 * h);
    for (int r = 0; r < 12; ++r) {
      EXPECT_NEAR(J(r, c), fd[r], 1e-6 * (std::abs(fd[r]) + J.col(c).norm()))
          << "row " << r << " col " << c;
    }
  }
}

}  // namespace
}  // namespace aerofit
