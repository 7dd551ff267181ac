// The element loop (MODEL.md section 4, the hot path): the sums over a
// body's elements from which wrench.h builds the drag and lift, written once
// on the scalar type T and run in the body frame B. U = V_B (the air velocity
// v_W - wind expressed in B), w = w_B, up = R_WB^T z_W; for each element
// u = U + w x c (c its centroid in B), its drag A |u| u, and for a prism cell
// its lift A |u|^2 l with l = +-(u x c)/|u x c| (lift never points down).
//
// The double instance is compiled for several instruction sets
// (element_loops.cc); the Jacobian the Jets use is element_jacobian.h's.
#ifndef AEROFIT_CORE_ELEMENT_LOOPS_H_
#define AEROFIT_CORE_ELEMENT_LOOPS_H_

#include <cmath>
#include <type_traits>

#include "aerofit/core/coefficient_law.h"
#include "aerofit/core/coefficients.h"
#include "aerofit/core/element_mesh.h"
#include "aerofit/core/scalar.h"

namespace aerofit {

// Threshold below which a cross product counts as zero (MODEL.md section 4).
constexpr double kDegenerateRatio = 1e-9;

// Sums over elements before the constant factors are applied, body frame:
//   drag_u  = sum A |u| u,          drag_cu = sum A |u| (c x u)
//   lift_n  = sum A |u|^2 l,        lift_cn = sum A |u|^2 (c x l)
template <typename T>
struct ElementSums {
  Vec3<T> drag_u = Vec3<T>::Zero(), drag_cu = Vec3<T>::Zero();
  Vec3<T> lift_n = Vec3<T>::Zero(), lift_cn = Vec3<T>::Zero();
};

// The half-width D of the band around a prism cell's flip line, squared.
// n_up = z . (u x c) changes sign on the line; as a function of the position
// c in the cell's plane (normal N), with up = z_W expressed in B,
//   grad_c n_up = up x U + w (up . c) + up (w . c) - 2 c (up . w),
// and the line lies at distance |n_up| / |grad_perp| from the centroid. A
// cell of side sqrt(A) whose centroid is that close has the fraction
// 1/2 + n_up / (|grad_perp| sqrt(A)) of its area on the positive side, so
// its area-averaged sign is about x = n_up / D with D = kCellAverageBand
// sqrt(A) |grad_perp| (kCellAverageBand = 1/2). A round cell's fraction grows
// with the chord, which vanishes at the cell's edge; the weight used,
// x (3 - x^2) / 2 for |x| < 1 and sign(x) outside, has that profile (its
// slope is 3/2 (1 - x^2)). It keeps the flight continuously differentiable,
// which a solver and a central difference both need.
constexpr double kCellAverageBand = 0.5;

// The loop invariants of grad_c n_up: it is a + M c with a = up x U and the
// symmetric M = w up^T + up w^T - 2 (up . w) I.
template <typename T>
struct StraddleGradient {
  StraddleGradient(const Vec3<T>& U, const Vec3<T>& w, const Vec3<T>& up) {
    const T up_w = up[0] * w[0] + up[1] * w[1] + up[2] * w[2];
    a0 = up[1] * U[2] - up[2] * U[1];
    a1 = up[2] * U[0] - up[0] * U[2];
    a2 = up[0] * U[1] - up[1] * U[0];
    m00 = 2.0 * (w[0] * up[0] - up_w);
    m11 = 2.0 * (w[1] * up[1] - up_w);
    m22 = 2.0 * (w[2] * up[2] - up_w);
    m01 = w[0] * up[1] + up[0] * w[1];
    m02 = w[0] * up[2] + up[0] * w[2];
    m12 = w[1] * up[2] + up[1] * w[2];
  }
  // D^2 of the cell at c with unit normal N and area A.
  T Width2(double c0, double c1, double c2, double N0, double N1, double N2, double A) const {
    T g0 = a0 + m00 * c0 + m01 * c1 + m02 * c2;
    T g1 = a1 + m01 * c0 + m11 * c1 + m12 * c2;
    T g2 = a2 + m02 * c0 + m12 * c1 + m22 * c2;
    const T gN = g0 * N0 + g1 * N1 + g2 * N2;
    // |g - (g . N) N|^2 for the unit normal N.
    return (kCellAverageBand * kCellAverageBand * A) * (g0 * g0 + g1 * g1 + g2 * g2 - gN * gN);
  }
  T a0, a1, a2, m00, m01, m02, m11, m12, m22;
};

template <typename T>
inline T LiftStraddleWidth2(const ElementMesh& mesh, int e, const Vec3<T>& U, const Vec3<T>& w,
                            const Vec3<T>& up) {
  return StraddleGradient<T>(U, w, up).Width2(mesh.cx[e], mesh.cy[e], mesh.cz[e], mesh.nx[e],
                                              mesh.ny[e], mesh.nz[e], mesh.area[e]);
}

// The lift rule of an element loop, a compile-time choice so that each
// version vectorises without branches.
enum class LiftRule { kNone, kSign, kCellAverage };

// One prism cell's lift weight over |n|, rq = r / |n|, with r the sign of
// n_up = n . up or the cell-average weight; its lift sum term is
// A |u|^2 rq n (n = u x c), and 0 where it has no lift (rq = 0). s2 = |u|^2,
// n2 = |n|^2, c2 = |c|^2, D2 = LiftStraddleWidth2 (cell average only).
// Inside the band the weight is x (3 - x^2) / 2 with x = n_up / D, so
// that with q = 1 / (|n| D) and x^2 = n_up^2 |n|^2 q^2, rq = n_up q (3 -
// x^2) / 2; outside it is the sign, rq = +-q with q = 1 / |n|. Either way
// one square root and one division, as for the plain sign. (Outside, the
// inside formula with D = |n_up| gives the same to rounding, but costs the
// vector loop, element_loops_simd.inc, 7 more operations a cell.)
template <bool kCellAverageSign, typename T>
inline T LiftWeightOverNorm(const T& s2, const T& n2, const T& n_up, double c2, const T& D2) {
  using std::sqrt;
  constexpr double r2 = kDegenerateRatio * kDegenerateRatio;
  // |n| > 1e-9 |u||c|  <=>  n2 > 1e-18 s2 c2
  // A horizontal n (face-on flow) has no defined "up" side: rounding would
  // pick the sign of each element at random, so such an element gets no
  // lift (the mean of the two choices); see docs/MODEL_NOTES.md. Inside a
  // cell-average band of real width (D > 1e-9 |n|) the weight is smooth
  // through n_up = 0 and vanishes there, so it needs no cut-off, and one
  // would zero its derivative ("Degenerate branches"). A band as narrow as
  // rounding (face-on flow without spin, D -> 0) is cut as before: there
  // the lift's direction jumps with the sign of any tilt.
  // (`&` rather than `&&`: no branch in the loop, so that it vectorises.)
  const T nup2 = n_up * n_up;
  const bool has_direction = n2 > T(r2 * c2) * s2;
  const bool has_up_side = nup2 > T(r2) * n2;
  if constexpr (kCellAverageSign) {
    const bool inside = nup2 < D2;
    const bool has_lift = has_direction & (has_up_side | (inside & (D2 > T(r2) * n2)));
    const T q = T(1) / sqrt(has_lift ? (inside ? T(n2 * D2) : n2) : T(1));
    const T x2 = nup2 * n2 * (q * q);
    const T sign = n_up < T(0) ? T(-q) : q;
    return has_lift ? (inside ? T(n_up * q * (T(1.5) - T(0.5) * x2)) : sign) : T(0);
  } else {
    const bool has_lift = has_direction & has_up_side;
    const T q = T(1) / sqrt(has_lift ? n2 : T(1));
    return has_lift ? T(n_up < T(0) ? -q : q) : T(0);
  }
}

// The element loop (the hot path), drag and lift in one pass. U = R^T (v -
// wind) and w = w_B in the body frame; up = R^T z_W, the world vertical in
// the body frame (lift never points down).
template <LiftRule kRule, typename T>
inline void ElementLoop(const ElementMesh& mesh, const Vec3<T>& U, const Vec3<T>& w,
                        const Vec3<T>& up, ElementSums<T>* sums) {
  using std::sqrt;
  const double* cx = mesh.cx.data();
  const double* cy = mesh.cy.data();
  const double* cz = mesh.cz.data();
  const double* A = mesh.area.data();
  const double* Nx = mesh.nx.data();
  const double* Ny = mesh.ny.data();
  const double* Nz = mesh.nz.data();
  const int n = static_cast<int>(mesh.size());
  const T Ux = U[0], Uy = U[1], Uz = U[2];
  const T wx = w[0], wy = w[1], wz = w[2];
  const T upx = up[0], upy = up[1], upz = up[2];
  const StraddleGradient<T> grad(U, w, up);
  T du0(0), du1(0), du2(0), dc0(0), dc1(0), dc2(0);
  T ln0(0), ln1(0), ln2(0), lc0(0), lc1(0), lc2(0);
  for (int e = 0; e < n; ++e) {
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    // u = U + w x c
    const T ux = Ux + wy * c2 - wz * c1;
    const T uy = Uy + wz * c0 - wx * c2;
    const T uz = Uz + wx * c1 - wy * c0;
    const T s2 = ux * ux + uy * uy + uz * uz;
    // (sqrt(0) is 0 in double; a Jet's would carry an infinite derivative.)
    T s;
    if constexpr (std::is_same_v<T, double>) {
      s = sqrt(s2);
    } else {
      s = s2 > T(0) ? T(sqrt(s2)) : T(0);
    }
    const T kd = A[e] * s;
    du0 += kd * ux;
    du1 += kd * uy;
    du2 += kd * uz;
    // n = u x c (paper: v_ele x r_eo); the drag's c x u is -n.
    const T nx = uy * c2 - uz * c1;
    const T ny = uz * c0 - ux * c2;
    const T nz = ux * c1 - uy * c0;
    dc0 -= kd * nx;
    dc1 -= kd * ny;
    dc2 -= kd * nz;
    if constexpr (kRule != LiftRule::kNone) {
      const T n2 = nx * nx + ny * ny + nz * nz;
      const T n_up = nx * upx + ny * upy + nz * upz;
      const double cc = c0 * c0 + c1 * c1 + c2 * c2;
      T k;
      if constexpr (kRule == LiftRule::kCellAverage) {
        const T D2 = grad.Width2(c0, c1, c2, Nx[e], Ny[e], Nz[e], A[e]);
        k = (A[e] * s2) * LiftWeightOverNorm<true>(s2, n2, n_up, cc, D2);
      } else {
        k = (A[e] * s2) * LiftWeightOverNorm<false>(s2, n2, n_up, cc, T(0));
      }
      ln0 += k * nx;
      ln1 += k * ny;
      ln2 += k * nz;
      lc0 += k * (c1 * nz - c2 * ny);
      lc1 += k * (c2 * nx - c0 * nz);
      lc2 += k * (c0 * ny - c1 * nx);
    }
  }
  sums->drag_u += Vec3<T>(du0, du1, du2);
  sums->drag_cu += Vec3<T>(dc0, dc1, dc2);
  if constexpr (kRule != LiftRule::kNone) {
    sums->lift_n += Vec3<T>(ln0, ln1, ln2);
    sums->lift_cn += Vec3<T>(lc0, lc1, lc2);
  }
}

// The element loop for a run-time family and sign rule. `with_lift` is true
// for prism cells.
template <typename T>
inline void AccumulateElements(const ElementMesh& mesh, const Vec3<T>& U, const Vec3<T>& w,
                               const Vec3<T>& up, bool with_lift, ElementSums<T>* sums,
                               LiftSign lift_sign = LiftSign::kCellAverage) {
  if (!with_lift) {
    ElementLoop<LiftRule::kNone>(mesh, U, w, up, sums);
  } else if (lift_sign == LiftSign::kCellAverage) {
    ElementLoop<LiftRule::kCellAverage>(mesh, U, w, up, sums);
  } else {
    ElementLoop<LiftRule::kSign>(mesh, U, w, up, sums);
  }
}

// The drag sums of a body whose cd is a law of each element's own Reynolds
// number (coefficient_law.h, Re_element): each element's term A |u| u
// weighted by cd(rho |u| L / mu). `law_parameters` are the law's own (from
// its offset); `re_per_speed` = rho L / mu. Not the hot path: only bodies
// with such a law run it, in place of the constant cd's factor.
template <typename T>
inline void ElementDragSumsOfLaw(const ElementMesh& mesh, const Vec3<T>& U, const Vec3<T>& w,
                                 const CoefficientLaw& law, const T* law_parameters,
                                 const T& re_per_speed, Vec3<T>* drag_u, Vec3<T>* drag_cu) {
  using std::sqrt;
  const int n = static_cast<int>(mesh.size());
  T du0(0), du1(0), du2(0), dc0(0), dc1(0), dc2(0);
  for (int e = 0; e < n; ++e) {
    const double cx = mesh.cx[e], cy = mesh.cy[e], cz = mesh.cz[e];
    const T ux = U[0] + (w[1] * cz - w[2] * cy);
    const T uy = U[1] + (w[2] * cx - w[0] * cz);
    const T uz = U[2] + (w[0] * cy - w[1] * cx);
    const T s2 = ux * ux + uy * uy + uz * uz;
    if (!(ValueOf(s2) > 0.0)) continue;  // no flow at this element: no drag
    const T s = sqrt(s2);
    const T k = mesh.area[e] * s * EvaluateLaw(law, law_parameters, T(re_per_speed * s));
    du0 += k * ux;
    du1 += k * uy;
    du2 += k * uz;
    dc0 += k * (cy * uz - cz * uy);
    dc1 += k * (cz * ux - cx * uz);
    dc2 += k * (cx * uy - cy * ux);
  }
  *drag_u = Vec3<T>(du0, du1, du2);
  *drag_cu = Vec3<T>(dc0, dc1, dc2);
}

// The double instance, compiled for several instruction sets and picked at
// run time (MODEL.md section 11): portable, and wide where the CPU allows.
void AccumulateElementsDouble(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                              const Vec3<double>& up, bool with_lift, LiftSign lift_sign,
                              ElementSums<double>* sums);

}  // namespace aerofit

#endif  // AEROFIT_CORE_ELEMENT_LOOPS_H_
