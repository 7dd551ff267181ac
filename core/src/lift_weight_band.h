// The derivative of the cell-average lift weights over a list of cells in
// the band around their flip line (element_jacobian.h,
// AccumulateLiftWeightJacobian). Shared by lift_weight_jacobian.cc and
// element_jacobian.cc, whose Jacobian pass finds the band on its way;
// inlined into each one's target clones.
#ifndef AEROFIT_CORE_SRC_LIFT_WEIGHT_BAND_H_
#define AEROFIT_CORE_SRC_LIFT_WEIGHT_BAND_H_

#include <cmath>

#include "aerofit/core/element_jacobian.h"

namespace aerofit {
namespace lift_weight_band {

// The weight's derivative. For an in-band cell (see wrench.h), with
// u = U + w x c, n = u x c, G = A |u|^2 n/|n|, x = n_up / D and
// D^2 = LiftStraddleWidth2: the lift is r G with r = x (3 - x^2)/2, and
//   dr = 3/2 (1 - x^2) (dn_up - x dD) / D, where
//   dn_up/dU = c x up, dn_up/dw = c (up . c) - |c|^2 up, dn_up/dup = n;
//   dD = D (g^T / |g|^2) dgrad, g = grad_c n_up projected on the cell's
//   plane, dgrad/dU = [up]x, dgrad/dw = (up . c) I + up c^T - 2 c up^T,
//   dgrad/dup = -[U]x + w c^T + (w . c) I - 2 c w^T, so that
//   g^T dgrad = [(g x up)^T, (up . c) g^T + (g . up) c^T - 2 (g . c) up^T,
//                (U x g)^T + (g . w) c^T + (w . c) g^T - 2 (g . c) w^T]
// (g is orthogonal to N, so the projection's derivative drops out).

inline void Cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
inline double Dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Adds, for the cells band[0..count), their weight's derivative to
// *jacobian (rows lift_n, lift_cn; columns U, w, up). A listed cell that
// fails the generic loop's tests adds zero, so a list may hold more cells
// than the band.
inline void AccumulateBandWeightJacobian(const ElementMesh& mesh, const Vec3<double>& U,
                                         const Vec3<double>& w, const Vec3<double>& up,
                                         const int* band, int count, LiftWeightJacobian* jacobian) {
  constexpr double r2 = kDegenerateRatio * kDegenerateRatio;
  const double* cx = mesh.cx.data();
  const double* cy = mesh.cy.data();
  const double* cz = mesh.cz.data();
  const double* Nx = mesh.nx.data();
  const double* Ny = mesh.ny.data();
  const double* Nz = mesh.nz.data();
  const double* A = mesh.area.data();
  const int in_band = count;
  const double Uv[3] = {U[0], U[1], U[2]}, wv[3] = {w[0], w[1], w[2]};
  const double upv[3] = {up[0], up[1], up[2]};
  const double up_w = Dot(upv, wv);
  double up_x_U[3];
  Cross(upv, Uv, up_x_U);
  const StraddleGradient<double> grad(U, w, up);
  // Rows lift_n (0-2) and lift_cn (3-5), columns U, w, up. The listed cells
  // in one loop without branches, which vectorises (gathers): a cell that
  // fails the generic loop's tests adds zero.
  double F[6][9] = {};
  for (int j = 0; j < in_band; ++j) {
    const int e = band[j];
    const double c[3] = {cx[e], cy[e], cz[e]};
    double wc[3], u[3], nv[3];
    Cross(wv, c, wc);
    for (int k = 0; k < 3; ++k) u[k] = Uv[k] + wc[k];
    Cross(u, c, nv);
    const double s2 = Dot(u, u), n2 = Dot(nv, nv), cc = Dot(c, c);
    const double n_up = Dot(nv, upv);
    const double nup2 = n_up * n_up;
    const double D2 = grad.Width2(c[0], c[1], c[2], Nx[e], Ny[e], Nz[e], A[e]);
    // The generic loop's exact tests: a defined lift direction, inside the
    // band, with an up side or a band of real width (where the weight is
    // smooth through n_up = 0).
    const bool counts = (n2 > r2 * cc * s2) & (nup2 < D2) & ((nup2 > r2 * n2) | (D2 > r2 * n2));
    const double D = std::sqrt(counts ? D2 : 1.0);
    const double x = n_up / D;
    const double up_c = Dot(upv, c), w_c = Dot(wv, c);
    // g, projected on the cell's plane
    const double Nv[3] = {Nx[e], Ny[e], Nz[e]};
    double g[3];
    for (int k = 0; k < 3; ++k) g[k] = up_x_U[k] + wv[k] * up_c + upv[k] * w_c - 2.0 * up_w * c[k];
    const double gN = Dot(g, Nv);
    for (int k = 0; k < 3; ++k) g[k] -= gN * Nv[k];
    const double g_up = Dot(g, upv), g_w = Dot(g, wv), g_c = Dot(g, c), gg = Dot(g, g);
    double g_x_up[3], U_x_g[3], c_x_up[3];
    Cross(g, upv, g_x_up);
    Cross(Uv, g, U_x_g);
    Cross(c, upv, c_x_up);
    // dr = (3/2 (1 - x^2) / D) (dn_up - x dD), dD = (D / |g|^2) g^T dgrad.
    const double t = counts ? 1.5 * (1.0 - x * x) / D : 0.0;
    const double xd = x * D / (counts ? gg : 1.0);
    double dr[9];
    for (int k = 0; k < 3; ++k) {
      dr[k] = t * (c_x_up[k] - xd * g_x_up[k]);
      dr[3 + k] =
          t * (c[k] * up_c - cc * upv[k] - xd * (up_c * g[k] + g_up * c[k] - 2.0 * g_c * upv[k]));
      dr[6 + k] = t * (nv[k] - xd * (U_x_g[k] + g_w * c[k] + w_c * g[k] - 2.0 * g_c * wv[k]));
    }
    // G = A |u|^2 n/|n| and c x G
    const double kG = A[e] * s2 / std::sqrt(counts ? n2 : 1.0);
    double G[6] = {kG * nv[0], kG * nv[1], kG * nv[2]};
    Cross(c, G, G + 3);
    for (int r = 0; r < 6; ++r) {
      for (int k = 0; k < 9; ++k) F[r][k] += G[r] * dr[k];
    }
  }
  for (int r = 0; r < 6; ++r) {
    for (int k = 0; k < 9; ++k) (*jacobian)(r, k) += F[r][k];
  }
}

}  // namespace lift_weight_band
}  // namespace aerofit

#endif  // AEROFIT_CORE_SRC_LIFT_WEIGHT_BAND_H_
