// The element loop: the Jets' fast path (double values plus a hand-derived
// Jacobian) against the generic loop run on Jets, and against finite
// differences.
#include "aerofit/core/wrench.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "test_util.h"

namespace aerofit {
namespace {

using Jet = ceres::Jet<double, 9>;

void CompareFastAndGeneric(const Scenario& s, unsigned seed, int* straddled) {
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
    // The orientation's derivatives reach the sums through up (the
    // cell-average sign depends on it).
    for (int i = 0; i < 3; ++i) up[i] = Jet(upd[i], 6 + i);
    ElementSums<Jet> fast, generic, centroid;
    ElementSumsFor(s.body.mesh, U, w, up, &fast);
    AccumulateElements(s.body.mesh, U, w, up, s.body.family() == ElementFamily::kPrism, &generic);
    AccumulateElements(s.body.mesh, U, w, up, s.body.family() == ElementFamily::kPrism, &centroid,
                       LiftSign::kCentroid);
    // Cells that the flip line cuts make the two signs differ: count the
    // trials where they do, so that the straddle correction is exercised.
    if ((generic.lift_n[0].a - centroid.lift_n[0].a) != 0.0) ++*straddled;
    const Vec3<Jet>* a[4] = {&fast.drag_u, &fast.drag_cu, &fast.lift_n, &fast.lift_cn};
    const Vec3<Jet>* b[4] = {&generic.drag_u, &generic.drag_cu, &generic.lift_n, &generic.lift_cn};
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < 3; ++i) {
        const Jet& x = (*a[k])[i];
        const Jet& y = (*b[k])[i];
        const double scale = std::abs(y.a) + y.v.norm() + 1e-12;
        ASSERT_NEAR(x.a, y.a, 1e-11 * scale) << "sum " << k << " comp " << i;
        for (int d = 0; d < 9; ++d) {
          ASSERT_NEAR(x.v[d], y.v[d], 1e-10 * scale)
              << "sum " << k << " comp " << i << " derivative " << d;
        }
      }
    }
  }
}

TEST(Wrench, JetFastPathEqualsGenericLoopForDiscCells) {
  int straddled = 0;
  CompareFastAndGeneric(testing::ScenarioFromJson(R"({
    "format": "aerofit.scenario/1",
    "body": {"kind": "disc", "radius": 0.13, "thickness": 0.025, "mass": 0.038},
    "coefficients": {"cd": 0.03, "cl": 0.085},
    "launch": {"speed": 7, "pitch_deg": 11, "height": 1}})"),
                        1, &straddled);
  EXPECT_GE(straddled, 15) << "of 20 trials";
}

// 35 cells: the band is listed in chunks of 8, and the last chunk is short.
TEST(Wrench, JetFastPathEqualsGenericLoopForACoarseDisc) {
  int straddled = 0;
  CompareFastAndGeneric(testing::ScenarioFromJson(R"({
    "format": "aerofit.scenario/1",
    "body": {"kind": "disc", "radius": 0.13, "thickness": 0.025, "mass": 0.038,
             "rings": 5, "sectors": 7},
    "coefficients": {"cd": 0.03, "cl": 0.085},
    "launch": {"speed": 7, "pitch_deg": 11, "height": 1}})"),
                        3, &straddled);
  EXPECT_GE(straddled, 10) << "of 20 trials";
}

TEST(Wrench, JetFastPathEqualsGenericLoopForSurfacePatches) {
  int straddled = 0;
  CompareFastAndGeneric(testing::ScenarioFromJson(R"({
    "format": "aerofit.scenario/1",
    "body": {"kind": "superellipsoid", "a": 0.145, "b": 0.0955, "c": 0.0955,
             "n_lat": 12, "n_lon": 16, "mass": 0.43},
    "coefficients": {"cd": 0.1, "cm": 0.31},
    "launch": {"speed": 20, "pitch_deg": 30, "height": 0}})"),
                        2, &straddled);
  EXPECT_EQ(straddled, 0) << "surface patches have no lift";
}

// The hand-derived Jacobians against central differences of the generic
// double loop, for both lift signs. With the cell-average sign the sums are
// continuous; the test state has cells on the flip line (checked).
TEST(Wrench, JacobianMatchesCentralDifferencesOfTheDoubleLoop) {
  const Scenario s = testing::ScenarioFromJson(R"({
    "format": "aerofit.scenario/1",
    "body": {"kind": "disc", "radius": 0.13, "thickness": 0.025, "mass": 0.038,
             "rings": 6, "sectors": 12},
    "coefficients": {"cd": 0.03, "cl": 0.085},
    "launch": {"speed": 7, "pitch_deg": 11, "height": 1}})");
  const Vec3<double> U(7.0, 0.5, -1.2), w(0.3, -0.2, 50.0);
  const Vec3<double> up = Vec3<double>(0.05, -0.1, 1.0).normalized();
  for (LiftSign sign : {LiftSign::kCellAverage, LiftSign::kCentroid}) {
    SCOPED_TRACE(LiftSignName(sign));
    ElementSums<double> sd;
    ElementJacobian J;
    // The weight's derivative as the Jacobian pass gives it (the Jets' path,
    // which finds the band on its way) and on its own.
    LiftWeightJacobian F_with_J = LiftWeightJacobian::Constant(-1.0);
    AccumulateElementsJacobian(s.body.mesh, U, w, up, true, sign, &sd, &J, &F_with_J);
    Eigen::Matrix<double, 12, 9> full = Eigen::Matrix<double, 12, 9>::Zero();
    full.leftCols<6>() = J;
    if (sign == LiftSign::kCellAverage) {
      LiftWeightJacobian F;
      AccumulateLiftWeightJacobian(s.body.mesh, U, w, up, &F);
      EXPECT_GT(F.norm(), 0.0) << "no cell on the flip line";
      EXPECT_LE((F_with_J - F).norm(), 1e-12 * F.norm());
      full.bottomRows<6>() += F;
    } else {
      EXPECT_EQ(F_with_J, LiftWeightJacobian::Constant(-1.0)) << "no weight derivative to give";
    }
    auto sums = [&](const Vec3<double>& u, const Vec3<double>& ww, const Vec3<double>& z) {
      ElementSums<double> r;
      AccumulateElements(s.body.mesh, u, ww, z, true, &r, sign);
      Eigen::Matrix<double, 12, 1> out;
      out << r.drag_u, r.drag_cu, r.lift_n, r.lift_cn;
      return out;
    };
    Eigen::Matrix<double, 12, 1> value;
    value << sd.drag_u, sd.drag_cu, sd.lift_n, sd.lift_cn;
    const Eigen::Matrix<double, 12, 1> generic = sums(U, w, up);
    for (int r = 0; r < 12; ++r) {
      EXPECT_NEAR(value[r], generic[r], 1e-12 * generic.norm()) << "row " << r;
    }
    // The centroid sign holds the lift sign constant: no up column.
    const int columns = sign == LiftSign::kCellAverage ? 9 : 6;
    for (int c = 0; c < columns; ++c) {
      const double h = 1e-7;
      Vec3<double> in[2][3] = {{U, w, up}, {U, w, up}};
      in[0][c / 3][c % 3] += h;
      in[1][c / 3][c % 3] -= h;
      const Eigen::Matrix<double, 12, 1> fd =
          (sums(in[0][0], in[0][1], in[0][2]) - sums(in[1][0], in[1][1], in[1][2])) / (2 * h);
      for (int r = 0; r < 12; ++r) {
        EXPECT_NEAR(full(r, c), fd[r], 1e-6 * (std::abs(fd[r]) + full.col(c).norm()))
            << "row " << r << " col " << c;
      }
    }
  }
}

// The degenerate branches of the element loop (docs/MODEL_NOTES.md,
// "Degenerate branches"), each at its boundary: Jets (the generic loop and the
// fast path) against central differences of the double loop.
using Sums12 = Eigen::Matrix<double, 12, 1>;
using Derivative12x9 = Eigen::Matrix<double, 12, 9>;

ElementMesh OneCell(ElementFamily family, const Vec3<double>& c) {
  ElementMesh mesh;
  mesh.family = family;
  mesh.Add(c, 1e-3, Eigen::Vector3d::UnitZ());
  mesh.FinishGeometry();
  return mesh;
}

Sums12 DoubleSums(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                  const Vec3<double>& up) {
  ElementSums<double> r;
  AccumulateElements(mesh, U, w, up, mesh.family == ElementFamily::kPrism, &r);
  Sums12 out;
  out << r.drag_u, r.drag_cu, r.lift_n, r.lift_cn;
  return out;
}

// The sums' derivative with respect to (U, w, up) by Jets: through the fast
// path (`fast`) or the generic loop.
Derivative12x9 JetDerivative(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                             const Vec3<double>& up, bool fast) {
  Vec3<Jet> Uj, wj, upj;
  for (int i = 0; i < 3; ++i) {
    Uj[i] = Jet(U[i], i);
    wj[i] = Jet(w[i], 3 + i);
    upj[i] = Jet(up[i], 6 + i);
  }
  ElementSums<Jet> r;
  if (fast) {
    ElementSumsFor(mesh, Uj, wj, upj, &r);
  } else {
    AccumulateElements(mesh, Uj, wj, upj, mesh.family == ElementFamily::kPrism, &r);
  }
  const Vec3<Jet>* v[4] = {&r.drag_u, &r.drag_cu, &r.lift_n, &r.lift_cn};
  Derivative12x9 d;
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 3; ++i) d.row(3 * k + i) = (*v[k])[i].v.transpose();
  }
  return d;
}

Derivative12x9 CentralDifferences(const ElementMesh& mesh, const Vec3<double>& U,
                                  const Vec3<double>& w, const Vec3<double>& up, double h) {
  Derivative12x9 d;
  for (int c = 0; c < 9; ++c) {
    Vec3<double> in[2][3] = {{U, w, up}, {U, w, up}};
    in[0][c / 3][c % 3] += h;
    in[1][c / 3][c % 3] -= h;
    d.col(c) = (DoubleSums(mesh, in[0][0], in[0][1], in[0][2]) -
                DoubleSums(mesh, in[1][0], in[1][1], in[1][2])) /
               (2 * h);
  }
  return d;
}

void ExpectJetsMatchCentralDifferences(const ElementMesh& mesh, const Vec3<double>& U,
                                       const Vec3<double>& w, const Vec3<double>& up, double h,
                                       double tol) {
  const Derivative12x9 fd = CentralDifferences(mesh, U, w, up, h);
  for (bool fast : {false, true}) {
    SCOPED_TRACE(fast ? "fast path" : "generic loop on Jets");
    const Derivative12x9 jet = JetDerivative(mesh, U, w, up, fast);
    ASSERT_TRUE(jet.allFinite());
    for (int c = 0; c < 9; ++c) {
      for (int r = 0; r < 12; ++r) {
        EXPECT_NEAR(jet(r, c), fd(r, c),
                    tol * (std::abs(fd(r, c)) + fd.col(c).norm()) + 1e-8 * fd.norm())
            << "row " << r << " col " << c;
      }
    }
  }
}

// n_up = (u x c) . up of cell e, its band half-width squared, and |n|^2.
struct CellUp {
  double n_up, D2, n2;
};
CellUp CellUpAt(const ElementMesh& mesh, int e, const Vec3<double>& U, const Vec3<double>& w,
                const Vec3<double>& up) {
  const Vec3<double> c(mesh.cx[e], mesh.cy[e], mesh.cz[e]);
  const Vec3<double> n = (U + w.cross(c)).cross(c);
  return {n.dot(up), LiftStraddleWidth2(mesh, e, U, w, up), n.squaredNorm()};
}

// A cell whose n is exactly horizontal (n_up = 0) but whose band is not
// empty: its cell-average weight x (3 - x^2)/2 passes smoothly through 0
// there, with slope 3/(2D). A cut-off at |n_up| <= 1e-9 |n| would leave the
// lift's value (0) but zero its derivative.
TEST(Wrench, CellAverageLiftKeepsItsDerivativeWhereACellHasNoUpSide) {
  const ElementMesh mesh = OneCell(ElementFamily::kPrism, Vec3<double>(0.1, 0, 0));
  const Vec3<double> U(3, 0, 5), w = Vec3<double>::Zero(), up = Vec3<double>::UnitZ();
  const CellUp cell = CellUpAt(mesh, 0, U, w, up);
  ASSERT_EQ(cell.n_up, 0.0);
  ASSERT_GT(cell.D2, 0.0);
  EXPECT_EQ(DoubleSums(mesh, U, w, up).segment<6>(6).norm(), 0.0);
  // d lift / d U_y: the weight's slope times A |u|^2 n/|n|, n_up = -0.1 u_y.
  const Derivative12x9 jet = JetDerivative(mesh, U, w, up, true);
  const double slope = 1.5 / std::sqrt(cell.D2) * -0.1 * 1e-3 * U.squaredNorm();
  const Vec3<double> n_hat = U.cross(Vec3<double>(0.1, 0, 0)).normalized();
  EXPECT_NEAR((jet.block<3, 1>(6, 1) - slope * n_hat).norm(), 0.0, 1e-12 * std::abs(slope));
  ExpectJetsMatchCentralDifferences(mesh, U, w, up, 1e-6, 1e-6);
}

// The same on a whole disc in a mirror-symmetric state (no sideslip, pitch
// and spin about y only): with an odd number of sectors a cell sits on the
// symmetry line, where rounding leaves n_up at 1e-16 of |n|.
TEST(Wrench, CellAverageLiftDerivativesOfASymmetricDiscMatchCentralDifferences) {
  const ElementMesh mesh = MakeDiscMesh(0.13, 0.025, 3, 7);
  const Vec3<double> U(7, 0, -1.2), w(0, 0.3, 0), up(std::sin(0.2), 0, std::cos(0.2));
  int on_line = 0;
  for (int e = 0; e < static_cast<int>(mesh.size()); ++e) {
    const CellUp cell = CellUpAt(mesh, e, U, w, up);
    if (cell.n_up * cell.n_up <= kDegenerateRatio * kDegenerateRatio * cell.n2 && cell.D2 > 0) {
      ++on_line;
    }
  }
  ASSERT_GE(on_line, 1) << "no cell without an up side";
  ExpectJetsMatchCentralDifferences(mesh, U, w, up, 1e-7, 1e-6);
}

// Face-on flow without spin: every cell's n is horizontal and the band is
// empty (D = 0). The lift is discontinuous there (its horizontal part flips
// with the sign of a small tilt), so the documented value is no lift, the
// mean of the two sides; it must be finite, with finite derivatives.
TEST(Wrench, FaceOnFlowWithoutSpinHasNoLiftAndFiniteDerivatives) {
  const ElementMesh mesh = MakeDiscMesh(0.13, 0.025, 3, 8);
  const Vec3<double> U(0, 0, -5), w = Vec3<double>::Zero(), up = Vec3<double>::UnitZ();
  for (int e = 0; e < static_cast<int>(mesh.size()); ++e) {
    ASSERT_EQ(CellUpAt(mesh, e, U, w, up).D2, 0.0);
  }
  EXPECT_EQ(DoubleSums(mesh, U, w, up).segment<6>(6).norm(), 0.0);
  for (bool fast : {false, true}) EXPECT_TRUE(JetDerivative(mesh, U, w, up, fast).allFinite());
  // A tilt of either sign gives a horizontal lift of opposite directions.
  const Sums12 plus = DoubleSums(mesh, Vec3<double>(1e-3, 0, -5), w, up);
  const Sums12 minus = DoubleSums(mesh, Vec3<double>(-1e-3, 0, -5), w, up);
  EXPECT_GT(std::abs(plus[6]), 1e-6);
  EXPECT_NEAR(plus[6], -minus[6], 1e-9 * std::abs(plus[6]));
}

// Flow along a cell's radius (u parallel to c): n = 0, no lift direction.
// |u|^2 n/|n| times the weight has a kink there (it grows like |n|), so no
// derivative exists; the value is 0 and the Jets stay finite.
TEST(Wrench, FlowAlongTheRadiusHasNoLiftAndFiniteDerivatives) {
  const ElementMesh mesh = OneCell(ElementFamily::kPrism, Vec3<double>(0.1, 0, 0));
  const Vec3<double> U(5, 0, 0), w = Vec3<double>::Zero(), up = Vec3<double>::UnitZ();
  EXPECT_EQ(DoubleSums(mesh, U, w, up).segment<6>(6).norm(), 0.0);
  for (bool fast : {false, true}) EXPECT_TRUE(JetDerivative(mesh, U, w, up, fast).allFinite());
}

// An element at rest in the air (u = U + w x c = 0): the drag A |u| u is
// continuously differentiable there with derivative 0, which is what the
// zero-speed guard gives.
TEST(Wrench, DragOfAnElementAtRestHasZeroDerivative) {
  for (ElementFamily family : {ElementFamily::kSurface, ElementFamily::kPrism}) {
    SCOPED_TRACE(FamilyName(family));
    // Exact in binary, so that u = 0 exactly however the products round.
    const Vec3<double> c(0, 0.0625, 0), w(0, 0, 8), up = Vec3<double>::UnitZ();
    const ElementMesh mesh = OneCell(family, c);
    const Vec3<double> U = -w.cross(c);  // (0.5, 0, 0)
    ASSERT_EQ((U + w.cross(c)).norm(), 0.0);
    EXPECT_EQ(DoubleSums(mesh, U, w, up).norm(), 0.0);
    for (bool fast : {false, true}) {
      const Derivative12x9 jet = JetDerivative(mesh, U, w, up, fast);
      ASSERT_TRUE(jet.allFinite());
      EXPECT_EQ(jet.topRows<6>().norm(), 0.0);
    }
    // The central difference is A h: zero to the step.
    EXPECT_LT(CentralDifferences(mesh, U, w, up, 1e-6).topRows<6>().norm(), 1e-8);
  }
}

}  // namespace
}  // namespace aerofit
