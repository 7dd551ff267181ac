// The element sums and their hand-derived Jacobian in double
// (element_jacobian.h): the drag rows for every element, the lift rows for
// prism cells.
#include "aerofit/core/element_jacobian.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>

#include "lift_weight_band.h"
#include "target_clones.h"

namespace aerofit {

// Per element, with u = U + w x c, du/dU = I and du/dw = [c]x^T, and
// P = |c|^2 I - c c^T = [c]x [c]x^T:
//   drag:  f = a u with a = A|u|, b = A/|u|, q = c x u:
//          df/du = a I + b u u^T, and summed over elements
//          d f/dU = Sa I + S(b u u^T),     d f/dw = [S(a c)]x^T + S(b u q^T),
//          d g/dU = [S(a c)]x + S(b q u^T), d g/dw = S(a P) + S(b q q^T)
//          for the moment g = c x f.
//   lift:  n = u x c, k = A |u|^2 sign/|n|, h = k n, p = c x n,
//          dh/du = n m^T + k [c]x^T with m = alpha u - beta p,
//          alpha = 2 A sign/|n|, beta = A |u|^2 sign/|n|^3, and as n is
//          orthogonal to c, c x m = gamma n with gamma = beta |c|^2 - alpha,
//          so that
//          d h/dU = S(n m^T) + [S(k c)]x^T,   d h/dw = S(gamma n n^T) - S(k P),
//          d l/dU = S(p m^T) + S(k P),        d l/dw = S(gamma p n^T) + [S(k|c|^2 c)]x^T
//          for the moment l = c x h.
// Only plain scalar sums: the loop vectorises like the double one.
namespace {

// Cross-product matrix [v]x.
Eigen::Matrix3d Skew(double x, double y, double z) {
  Eigen::Matrix3d m;
  m << 0, -z, y, z, 0, -x, -y, x, 0;
  return m;
}

// The drag sums and rows 0-5 of the Jacobian (surface patches); the lift
// rows are zeroed.
inline void DragJacobian(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                         ElementSums<double>* sums, ElementJacobian* jacobian) {
  const double* cx = mesh.cx.data();
  const double* cy = mesh.cy.data();
  const double* cz = mesh.cz.data();
  const double* A = mesh.area.data();
  const int n = static_cast<int>(mesh.size());
  const double Ux = U[0], Uy = U[1], Uz = U[2];
  const double wx = w[0], wy = w[1], wz = w[2];
  double du0 = 0, du1 = 0, du2 = 0, dc0 = 0, dc1 = 0, dc2 = 0;
  double sa = 0, sac0 = 0, sac1 = 0, sac2 = 0;
  double uu00 = 0, uu01 = 0, uu02 = 0, uu11 = 0, uu12 = 0, uu22 = 0;
  double uq00 = 0, uq01 = 0, uq02 = 0, uq10 = 0, uq11 = 0, uq12 = 0, uq20 = 0, uq21 = 0, uq22 = 0;
  double P00 = 0, P01 = 0, P02 = 0, P11 = 0, P12 = 0, P22 = 0;
  double qq00 = 0, qq01 = 0, qq02 = 0, qq11 = 0, qq12 = 0, qq22 = 0;
  for (int e = 0; e < n; ++e) {
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    const double ux = Ux + (wy * c2 - wz * c1);
    const double uy = Uy + (wz * c0 - wx * c2);
    const double uz = Uz + (wx * c1 - wy * c0);
    const double s2 = ux * ux + uy * uy + uz * uz;
    const double s = std::sqrt(s2);
    const double a = A[e] * s;
    const double b = s2 > 0 ? A[e] / (s > 0 ? s : 1.0) : 0.0;
    const double q0 = c1 * uz - c2 * uy;
    const double q1 = c2 * ux - c0 * uz;
    const double q2 = c0 * uy - c1 * ux;
    du0 += a * ux;
    du1 += a * uy;
    du2 += a * uz;
    dc0 += a * q0;
    dc1 += a * q1;
    dc2 += a * q2;
    sa += a;
    sac0 += a * c0;
    sac1 += a * c1;
    sac2 += a * c2;
    const double bu0 = b * ux, bu1 = b * uy, bu2 = b * uz;
    uu00 += bu0 * ux;
    uu01 += bu0 * uy;
    uu02 += bu0 * uz;
    uu11 += bu1 * uy;
    uu12 += bu1 * uz;
    uu22 += bu2 * uz;
    uq00 += bu0 * q0;
    uq01 += bu0 * q1;
    uq02 += bu0 * q2;
    uq10 += bu1 * q0;
    uq11 += bu1 * q1;
    uq12 += bu1 * q2;
    uq20 += bu2 * q0;
    uq21 += bu2 * q1;
    uq22 += bu2 * q2;
    const double cc = c0 * c0 + c1 * c1 + c2 * c2;
    P00 += a * (cc - c0 * c0);
    P01 -= a * c0 * c1;
    P02 -= a * c0 * c2;
    P11 += a * (cc - c1 * c1);
    P12 -= a * c1 * c2;
    P22 += a * (cc - c2 * c2);
    const double bq0 = b * q0, bq1 = b * q1, bq2 = b * q2;
    qq00 += bq0 * q0;
    qq01 += bq0 * q1;
    qq02 += bq0 * q2;
    qq11 += bq1 * q1;
    qq12 += bq1 * q2;
    qq22 += bq2 * q2;
  }
  sums->drag_u += Vec3<double>(du0, du1, du2);
  sums->drag_cu += Vec3<double>(dc0, dc1, dc2);
  Eigen::Matrix3d Suu, Suq, SP, Sqq;
  Suu << uu00, uu01, uu02, uu01, uu11, uu12, uu02, uu12, uu22;
  Suq << uq00, uq01, uq02, uq10, uq11, uq12, uq20, uq21, uq22;
  SP << P00, P01, P02, P01, P11, P12, P02, P12, P22;
  Sqq << qq00, qq01, qq02, qq01, qq11, qq12, qq02, qq12, qq22;
  const Eigen::Matrix3d Kac = Skew(sac0, sac1, sac2);
  jacobian->setZero();
  jacobian->block<3, 3>(0, 0) = sa * Eigen::Matrix3d::Identity() + Suu;
  jacobian->block<3, 3>(0, 3) = Kac.transpose() + Suq;
  jacobian->block<3, 3>(3, 0) = Kac + Suq.transpose();
  jacobian->block<3, 3>(3, 3) = SP + Sqq;
}

// The first pass of DragLiftJacobian: each cell's square roots and
// division, A |u|, b = A/|u|, from the weight over |n| rq and 1/|n|^2 the
// lift factors k = A |u|^2 rq, alpha = 2 A rq, beta = k/|n|^2, and with
// the cell-average sign n_up^2 - D^2 (negative inside the band). In a loop
// of their own their latency overlaps across cells; inside the long
// accumulating loop they stalled it. With t = |n| D inside the
// cell-average band, and t = |n| outside it and for the plain sign, one
// division r = 1/(|u| t) gives both 1/|u| = r t and q = 1/t = r |u|, from
// which rq is LiftWeightOverNorm's formula. The arguments are __restrict:
// the stores cannot touch the mesh, so that the loop vectorises without
// run-time alias checks.
template <bool kCellAverageSign>
inline void CellFactors(int n, const double* __restrict cx, const double* __restrict cy,
                        const double* __restrict cz, const double* __restrict A,
                        const double* __restrict Nx, const double* __restrict Ny,
                        const double* __restrict Nz, const Vec3<double>& U, const Vec3<double>& w,
                        const Vec3<double>& up, double* __restrict f_kd, double* __restrict f_b,
                        double* __restrict f_k, double* __restrict f_alpha,
                        double* __restrict f_beta, double* __restrict f_excess) {
  const double Ux = U[0], Uy = U[1], Uz = U[2];
  const double wx = w[0], wy = w[1], wz = w[2];
  const double upx = up[0], upy = up[1], upz = up[2];
  const StraddleGradient<double> grad(U, w, up);
  constexpr double r2 = kDegenerateRatio * kDegenerateRatio;
  for (int e = 0; e < n; ++e) {
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    const double ux = Ux + wy * c2 - wz * c1;
    const double uy = Uy + wz * c0 - wx * c2;
    const double uz = Uz + wx * c1 - wy * c0;
    const double s2 = ux * ux + uy * uy + uz * uz;
    const double s = std::sqrt(s2);
    f_kd[e] = A[e] * s;
    const double nx = uy * c2 - uz * c1;
    const double ny = uz * c0 - ux * c2;
    const double nz = ux * c1 - uy * c0;
    const double cc = c0 * c0 + c1 * c1 + c2 * c2;
    const double n2 = nx * nx + ny * ny + nz * nz;
    const double n_up = nx * upx + ny * upy + nz * upz;
    const double nup2 = n_up * n_up;
    const bool has_direction = n2 > (r2 * cc) * s2;
    const bool has_up_side = nup2 > r2 * n2;
    bool has_lift, inside = false;
    double band;  // D^2 inside the cell-average band, else 1 (the sign)
    if constexpr (kCellAverageSign) {
      const double D2 = grad.Width2(c0, c1, c2, Nx[e], Ny[e], Nz[e], A[e]);
      inside = nup2 < D2;
      has_lift = has_direction & (has_up_side | (inside & (D2 > r2 * n2)));
      band = inside ? D2 : 1.0;
      f_excess[e] = nup2 - D2;
    } else {
      has_lift = has_direction & has_up_side;
      band = 1.0;
    }
    // has_lift implies |u| > 0
    const double t = std::sqrt(has_lift ? n2 * band : 1.0);
    const double r = 1.0 / ((s > 0 ? s : 1.0) * t);
    f_b[e] = s2 > 0 ? A[e] * (r * t) : 0.0;
    const double q = r * s;
    double rq;
    if constexpr (kCellAverageSign) {
      const double x2 = nup2 * n2 * (q * q);
      const double sign = n_up < 0 ? -q : q;
      rq = has_lift ? (inside ? n_up * q * (1.5 - 0.5 * x2) : sign) : 0.0;
    } else {
      rq = has_lift ? (n_up < 0 ? -q : q) : 0.0;
    }
    const double k = (A[e] * s2) * rq;
    f_k[e] = k;
    f_alpha[e] = 2.0 * A[e] * rq;
    f_beta[e] = k * ((q * q) * band);
  }
}

// For prism cells: drag and lift and all 12 rows (the drag's q = c x u is
// -n), the lift weight held constant: the cells' factors (CellFactors),
// then the drag's sums and the lift's in a loop each. The values follow the
// double loop's formulas (element_loops.h), to rounding. With
// `weight_jacobian` (cell-average sign) also the weight's derivative, for
// the band's cells as CellFactors found them.
template <bool kCellAverageSign>
inline void DragLiftJacobian(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                             const Vec3<double>& up, ElementSums<double>* sums,
                             ElementJacobian* jacobian, LiftWeightJacobian* weight_jacobian) {
  const double* cx = mesh.cx.data();
  const double* cy = mesh.cy.data();
  const double* cz = mesh.cz.data();
  const double* A = mesh.area.data();
  const double* Nx = mesh.nx.data();
  const double* Ny = mesh.ny.data();
  const double* Nz = mesh.nz.data();
  const int n = static_cast<int>(mesh.size());
  const double Ux = U[0], Uy = U[1], Uz = U[2];
  const double wx = w[0], wy = w[1], wz = w[2];
  auto factors = std::make_unique_for_overwrite<double[]>(6 * static_cast<size_t>(n));
  double* f_kd = factors.get();
  double* f_b = f_kd + n;
  double* f_k = f_b + n;
  double* f_alpha = f_k + n;
  double* f_beta = f_alpha + n;
  double* f_excess = f_beta + n;
  CellFactors<kCellAverageSign>(n, cx, cy, cz, A, Nx, Ny, Nz, U, w, up, f_kd, f_b, f_k, f_alpha,
                                f_beta, f_excess);
  if (kCellAverageSign && weight_jacobian != nullptr) {
    // The cells in the band, listed without a branch per cell, in chunks
    // of 8 that mostly hold none.
    auto band = std::make_unique_for_overwrite<int[]>(static_cast<size_t>(n) + 1);
    int in_band = 0;
    for (int start = 0; start < n; start += 8) {
      const int end = std::min(start + 8, n);
      bool any = false;
      for (int e = start; e < end; ++e) any |= f_excess[e] < 0.0;
      if (!any) continue;
      for (int e = start; e < end; ++e) {
        band[in_band] = e;
        in_band += f_excess[e] < 0.0;
      }
    }
    weight_jacobian->setZero();
    lift_weight_band::AccumulateBandWeightJacobian(mesh, U, w, up, band.get(), in_band,
                                                   weight_jacobian);
  }
  // The drag's sums (rows 0-5), then the lift's (rows 6-11): two loops, as
  // their 82 sums in one spilled most of them to memory.
  double du0 = 0, du1 = 0, du2 = 0, dc0 = 0, dc1 = 0, dc2 = 0;
  double sa = 0, sac0 = 0, sac1 = 0, sac2 = 0;
  double uu00 = 0, uu01 = 0, uu02 = 0, uu11 = 0, uu12 = 0, uu22 = 0;
  double un[9] = {0};  // S(b u n^T) = -S(b u q^T)
  double aP00 = 0, aP01 = 0, aP02 = 0, aP11 = 0, aP12 = 0, aP22 = 0;
  double nn00 = 0, nn01 = 0, nn02 = 0, nn11 = 0, nn12 = 0, nn22 = 0;  // S(b n n^T)
  for (int e = 0; e < n; ++e) {
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    const double ux = Ux + wy * c2 - wz * c1;
    const double uy = Uy + wz * c0 - wx * c2;
    const double uz = Uz + wx * c1 - wy * c0;
    const double kd = f_kd[e], b = f_b[e];
    du0 += kd * ux;
    du1 += kd * uy;
    du2 += kd * uz;
    const double nx = uy * c2 - uz * c1;
    const double ny = uz * c0 - ux * c2;
    const double nz = ux * c1 - uy * c0;
    dc0 -= kd * nx;
    dc1 -= kd * ny;
    dc2 -= kd * nz;
    sa += kd;
    sac0 += kd * c0;
    sac1 += kd * c1;
    sac2 += kd * c2;
    const double bu0 = b * ux, bu1 = b * uy, bu2 = b * uz;
    uu00 += bu0 * ux;
    uu01 += bu0 * uy;
    uu02 += bu0 * uz;
    uu11 += bu1 * uy;
    uu12 += bu1 * uz;
    uu22 += bu2 * uz;
    const double bn0 = b * nx, bn1 = b * ny, bn2 = b * nz;
    nn00 += bn0 * nx;
    nn01 += bn0 * ny;
    nn02 += bn0 * nz;
    nn11 += bn1 * ny;
    nn12 += bn1 * nz;
    nn22 += bn2 * nz;
    const double nv[3] = {nx, ny, nz}, buv[3] = {bu0, bu1, bu2};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) un[3 * i + j] += buv[i] * nv[j];
    }
    const double cc = c0 * c0 + c1 * c1 + c2 * c2;
    aP00 += kd * (cc - c0 * c0);
    aP01 -= kd * (c0 * c1);
    aP02 -= kd * (c0 * c2);
    aP11 += kd * (cc - c1 * c1);
    aP12 -= kd * (c1 * c2);
    aP22 += kd * (cc - c2 * c2);
  }
  // The lift's sums in two loops as well (51 sums in one).
  double ln0 = 0, ln1 = 0, ln2 = 0, lc0 = 0, lc1 = 0, lc2 = 0;
  double skc0 = 0, skc1 = 0, skc2 = 0, skcc0 = 0, skcc1 = 0, skcc2 = 0;
  double kP00 = 0, kP01 = 0, kP02 = 0, kP11 = 0, kP12 = 0, kP22 = 0;
  double ncm00 = 0, ncm01 = 0, ncm02 = 0, ncm11 = 0, ncm12 = 0, ncm22 = 0;
  for (int e = 0; e < n; ++e) {
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    const double ux = Ux + wy * c2 - wz * c1;
    const double uy = Uy + wz * c0 - wx * c2;
    const double uz = Uz + wx * c1 - wy * c0;
    const double nx = uy * c2 - uz * c1;
    const double ny = uz * c0 - ux * c2;
    const double nz = ux * c1 - uy * c0;
    const double cc = c0 * c0 + c1 * c1 + c2 * c2;
    const double k = f_k[e];
    ln0 += k * nx;
    ln1 += k * ny;
    ln2 += k * nz;
    lc0 += k * (c1 * nz - c2 * ny);
    lc1 += k * (c2 * nx - c0 * nz);
    lc2 += k * (c0 * ny - c1 * nx);
    // c x m = -alpha n - beta c x (c x n) = gamma n, as n is orthogonal to
    // c: S(n (c x m)^T) is symmetric.
    const double gamma = f_beta[e] * cc - f_alpha[e];
    const double gn0 = gamma * nx, gn1 = gamma * ny, gn2 = gamma * nz;
    ncm00 += nx * gn0;
    ncm01 += nx * gn1;
    ncm02 += nx * gn2;
    ncm11 += ny * gn1;
    ncm12 += ny * gn2;
    ncm22 += nz * gn2;
    skc0 += k * c0;
    skc1 += k * c1;
    skc2 += k * c2;
    const double kcc = k * cc;
    skcc0 += kcc * c0;
    skcc1 += kcc * c1;
    skcc2 += kcc * c2;
    kP00 += k * (cc - c0 * c0);
    kP01 -= k * (c0 * c1);
    kP02 -= k * (c0 * c2);
    kP11 += k * (cc - c1 * c1);
    kP12 -= k * (c1 * c2);
    kP22 += k * (cc - c2 * c2);
  }
  double nm[9] = {0}, pm[9] = {0}, pcm[9] = {0};
  for (int e = 0; e < n; ++e) {
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    const double ux = Ux + wy * c2 - wz * c1;
    const double uy = Uy + wz * c0 - wx * c2;
    const double uz = Uz + wx * c1 - wy * c0;
    const double nx = uy * c2 - uz * c1;
    const double ny = uz * c0 - ux * c2;
    const double nz = ux * c1 - uy * c0;
    const double cc = c0 * c0 + c1 * c1 + c2 * c2;
    const double alpha = f_alpha[e], beta = f_beta[e];
    const double px = c1 * nz - c2 * ny;
    const double py = c2 * nx - c0 * nz;
    const double pz = c0 * ny - c1 * nx;
    const double m0 = alpha * ux - beta * px;
    const double m1 = alpha * uy - beta * py;
    const double m2 = alpha * uz - beta * pz;
    const double gamma = beta * cc - alpha;
    const double nv[3] = {nx, ny, nz}, pv[3] = {px, py, pz};
    const double mv[3] = {m0, m1, m2};
    const double gn[3] = {gamma * nx, gamma * ny, gamma * nz};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        nm[3 * i + j] += nv[i] * mv[j];
        pm[3 * i + j] += pv[i] * mv[j];
        pcm[3 * i + j] += pv[i] * gn[j];
      }
    }
  }
  sums->drag_u += Vec3<double>(du0, du1, du2);
  sums->drag_cu += Vec3<double>(dc0, dc1, dc2);
  sums->lift_n += Vec3<double>(ln0, ln1, ln2);
  sums->lift_cn += Vec3<double>(lc0, lc1, lc2);
  Eigen::Matrix3d Suu, Suq, SaP, Sqq;
  Suu << uu00, uu01, uu02, uu01, uu11, uu12, uu02, uu12, uu22;
  Suq = -Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(un);
  SaP << aP00, aP01, aP02, aP01, aP11, aP12, aP02, aP12, aP22;
  Sqq << nn00, nn01, nn02, nn01, nn11, nn12, nn02, nn12, nn22;
  const Eigen::Matrix3d Kac = Skew(sac0, sac1, sac2);
  jacobian->block<3, 3>(0, 0) = sa * Eigen::Matrix3d::Identity() + Suu;
  jacobian->block<3, 3>(0, 3) = Kac.transpose() + Suq;
  jacobian->block<3, 3>(3, 0) = Kac + Suq.transpose();
  jacobian->block<3, 3>(3, 3) = SaP + Sqq;
  Eigen::Matrix3d Snm, Sncm, Spm, Spcm, SkP;
  Snm = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(nm);
  Sncm << ncm00, ncm01, ncm02, ncm01, ncm11, ncm12, ncm02, ncm12, ncm22;
  Spm = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(pm);
  Spcm = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(pcm);
  SkP << kP00, kP01, kP02, kP01, kP11, kP12, kP02, kP12, kP22;
  jacobian->block<3, 3>(6, 0) = Snm + Skew(skc0, skc1, skc2).transpose();
  jacobian->block<3, 3>(6, 3) = Sncm - SkP;
  jacobian->block<3, 3>(9, 0) = Spm + SkP;
  jacobian->block<3, 3>(9, 3) = Spcm + Skew(skcc0, skcc1, skcc2).transpose();
}

}  // namespace

// Each clone inlines (flatten) the drag loop and both versions of the drag
// and lift loop.
AEROFIT_TARGET_CLONES_FLATTEN
void AccumulateElementsJacobian(const ElementMesh& mesh, const Vec3<double>& U,
                                const Vec3<double>& w, const Vec3<double>& up, bool with_lift,
                                LiftSign lift_sign, ElementSums<double>* sums,
                                ElementJacobian* jacobian, LiftWeightJacobian* weight_jacobian) {
  if (!with_lift) {
    DragJacobian(mesh, U, w, sums, jacobian);
  } else if (lift_sign == LiftSign::kCellAverage) {
    DragLiftJacobian<true>(mesh, U, w, up, sums, jacobian, weight_jacobian);
  } else {
    DragLiftJacobian<false>(mesh, U, w, up, sums, jacobian, nullptr);
  }
}

}  // namespace aerofit
