// The fused element loop (element_loops.h: drag and lift in one pass, the
// lift weight over |n| by one square root and one division) against the
// formulas of MODEL.md section 4 written out cell by cell, in long double.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "aerofit/core/element_jacobian.h"
#include "aerofit/core/element_loops.h"
#include "aerofit/core/element_mesh.h"

namespace aerofit {
namespace {

using Sums = Eigen::Matrix<long double, 12, 1>;

// The sums as MODEL.md states them: drag A |u| u and its moment c x (A |u| u);
// lift A |u|^2 r n/|n| with r the sign of n_up, or inside the band
// |n_up| < D the weight x (3 - x^2)/2, x = n_up/D, D^2 from the projected
// gradient. Also the absolute sums, the scale of rounding.
struct Textbook {
  Sums sums = Sums::Zero(), scale = Sums::Zero();
  int inside = 0, outside = 0;
};
Textbook TextbookSums(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                      const Vec3<double>& up, LiftSign rule) {
  using V = Eigen::Matrix<long double, 3, 1>;
  const V Ul = U.cast<long double>(), wl = w.cast<long double>(), upl = up.cast<long double>();
  Textbook t;
  for (int e = 0; e < static_cast<int>(mesh.size()); ++e) {
    const V c(mesh.cx[e], mesh.cy[e], mesh.cz[e]);
    const V N(mesh.nx[e], mesh.ny[e], mesh.nz[e]);
    const long double A = mesh.area[e];
    const V u = Ul + wl.cross(c);
    const V drag = A * u.norm() * u;
    const V n = u.cross(c);
    const long double n_up = n.dot(upl);
    long double r = n_up < 0 ? -1 : 1;
    if (rule == LiftSign::kCellAverage) {
      V g = upl.cross(Ul) + wl * upl.dot(c) + upl * wl.dot(c) - 2 * upl.dot(wl) * c;
      g -= g.dot(N) * N;
      const long double D = std::sqrt(kCellAverageBand * kCellAverageBand * A) * g.norm();
      if (std::abs(n_up) < D) {
        const long double x = n_up / D;
        r = x * (3 - x * x) / 2;
        ++t.inside;
      } else {
        ++t.outside;
      }
    }
    const V lift = A * u.squaredNorm() * r / n.norm() * n;
    const V terms[4] = {drag, c.cross(drag), lift, c.cross(lift)};
    for (int k = 0; k < 4; ++k) {
      t.sums.segment<3>(3 * k) += terms[k];
      t.scale.segment<3>(3 * k) += terms[k].cwiseAbs();
    }
  }
  return t;
}

Sums Library(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
             const Vec3<double>& up, LiftSign rule) {
  ElementSums<double> s;
  ElementSumsFor(mesh, U, w, up, &s, rule);  // the double clone the CPU runs
  Sums out;
  out << s.drag_u.cast<long double>(), s.drag_cu.cast<long double>(), s.lift_n.cast<long double>(),
      s.lift_cn.cast<long double>();
  return out;
}

TEST(ElementLoop, EqualsTheTextbookSumsToRounding) {
  const ElementMesh mesh = MakeDiscMesh(0.1375, 0.025, 16, 66);
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3<double> U(12.0 * g(rng), 12.0 * g(rng), 4.0 * g(rng));
    const Vec3<double> w(3.0 * g(rng), 3.0 * g(rng), 60.0 * g(rng));
    const Vec3<double> up = Vec3<double>(0.3 * g(rng), 0.3 * g(rng), 1.0).normalized();
    for (LiftSign rule : {LiftSign::kCellAverage, LiftSign::kCentroid}) {
      const Textbook t = TextbookSums(mesh, U, w, up, rule);
      inside += t.inside;
      outside += t.outside;
      const Sums lib = Library(mesh, U, w, up, rule);
      for (int i = 0; i < 12; ++i) {
        EXPECT_NEAR(static_cast<double>(lib[i]), static_cast<double>(t.sums[i]),
                    1e-13 * static_cast<double>(t.scale[i]))
            << "trial " << trial << " sum " << i << " rule " << LiftSignName(rule);
      }
    }
  }
  // Both sides of the band are exercised.
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100 * inside / 10);
}

// The double loop (AccumulateElementsDouble: on x86 with GCC, vectors of
// cells that skip the band's width where no cell can be in the band)
// against the generic loop on the scalar type, on meshes of 1056, 65 and 21
// cells (the last two end in a partial vector), in states whose vectors of 8
// have all, some or none of their cells in the band, and in degenerate flow.
TEST(ElementLoop, DoubleLoopEqualsTheGenericLoop) {
  const ElementMesh meshes[] = {MakeDiscMesh(0.1375, 0.025, 16, 66), MakeDiscMesh(0.1, 0.02, 5, 13),
                                MakeDiscMesh(0.13, 0.025, 3, 7)};
  std::mt19937 rng(23);
  std::normal_distribution<double> g(0.0, 1.0);
  int all_in = 0, some_in = 0, none_in = 0;
  for (const ElementMesh& mesh : meshes) {
    for (int trial = 0; trial < 60; ++trial) {
      // Fast flight, slow flight with spin (wide bands), face-on and no flow.
      const double speed = trial % 3 == 2 ? 0.01 : 12.0;
      Vec3<double> U(speed * g(rng), speed * g(rng), 4.0 * g(rng));
      Vec3<double> w(3.0 * g(rng), 3.0 * g(rng), 60.0 * g(rng));
      Vec3<double> up = Vec3<double>(0.3 * g(rng), 0.3 * g(rng), 1.0).normalized();
      if (trial == 0) U = Vec3<double>(0.0, 0.0, 10.0), w.setZero(), up = Vec3<double>::UnitZ();
      if (trial == 1) U.setZero(), w.setZero();
      ElementSums<double> lib, generic;
      AccumulateElementsDouble(mesh, U, w, up, true, LiftSign::kCellAverage, &lib);
      ElementLoop<LiftRule::kCellAverage, double>(mesh, U, w, up, &generic);
      const Vec3<double>* a[4] = {&lib.drag_u, &lib.drag_cu, &lib.lift_n, &lib.lift_cn};
      const Vec3<double>* b[4] = {&generic.drag_u, &generic.drag_cu, &generic.lift_n,
                                  &generic.lift_cn};
      // Relative to each sum, or for a moment that vanishes by symmetry to
      // its force times the body's radius.
      for (int k = 0; k < 4; ++k) {
        const double scale = b[k]->norm() + (k % 2 ? b[k - 1]->norm() * mesh.magnus_radius : 0.0);
        EXPECT_LE((*a[k] - *b[k]).norm(), 1e-13 * scale)
            << "cells " << mesh.size() << " trial " << trial << " sum " << k;
      }
      // How many vectors of 8 cells have cells in the band.
      for (int e0 = 0; e0 < static_cast<int>(mesh.size()); e0 += 8) {
        int in = 0, cells = 0;
        for (int e = e0; e < std::min(e0 + 8, static_cast<int>(mesh.size())); ++e, ++cells) {
          const Vec3<double> c(mesh.cx[e], mesh.cy[e], mesh.cz[e]);
          const double n_up = (U + w.cross(c)).cross(c).dot(up);
          in += n_up * n_up < LiftStraddleWidth2(mesh, e, U, w, up);
        }
        (in == cells ? all_in : in > 0 ? some_in : none_in) += 1;
      }
    }
  }
  EXPECT_GT(all_in, 3);
  EXPECT_GT(some_in, 10);
  EXPECT_GT(none_in, 10);
  std::printf("vectors of 8 with all, some, none of their cells in the band: %d %d %d\n", all_in,
              some_in, none_in);
}

// Outside the band the cell-average weight over |n| is the sign over |n|
// exactly (MODEL.md 4: sign(x) for |x| >= 1), as the vector loop computes
// it; at the band's edge the inside formula meets it, and inside it is
// x (3 - x^2) / 2 over |n|.
TEST(ElementLoop, OutsideTheBandTheWeightIsTheSignOverTheNorm) {
  const double s2 = 9.0, n2 = 2.0, c2 = 0.01, D2 = 0.25;
  for (const double n_up : {0.7, -0.7, 0.5000001, -1.3}) {
    const double rq = LiftWeightOverNorm<true>(s2, n2, n_up, c2, D2);
    EXPECT_EQ(rq, (n_up < 0 ? -1.0 : 1.0) / std::sqrt(n2)) << n_up;
  }
  // Just inside the edge |n_up| = D = 0.5: within rounding of the sign.
  const double edge = LiftWeightOverNorm<true>(s2, n2, 0.4999999, c2, D2);
  EXPECT_NEAR(edge, 1.0 / std::sqrt(n2), 1e-12);
  const double x = 0.2 / 0.5;
  EXPECT_NEAR(LiftWeightOverNorm<true>(s2, n2, -0.2, c2, D2), -x * (3 - x * x) / 2 / std::sqrt(n2),
              1e-15);
}

}  // namespace
}  // namespace aerofit
