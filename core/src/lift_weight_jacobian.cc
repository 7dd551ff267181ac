// The derivative of the cell-average lift weights (element_jacobian.h,
// AccumulateLiftWeightJacobian): a vectorised pass finds the cells in the
// band around their flip line, and only those few do the rest.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "aerofit/core/element_jacobian.h"
#include "lift_weight_band.h"
#include "target_clones.h"

namespace aerofit {

constexpr int kStraddleBlock = 64;

// n_up^2 - D^2 for the cells [start, start + count): negative inside the
// band. The pass that every evaluation makes, vectorised for the CPU like
// the element loops (inlined into AccumulateLiftWeightJacobian's clones).
static inline void StraddleExcess(const ElementMesh& mesh, int start, int count,
                                  const Vec3<double>& U, const Vec3<double>& w,
                                  const Vec3<double>& up, double* excess) {
  const double* cx = mesh.cx.data();
  const double* cy = mesh.cy.data();
  const double* cz = mesh.cz.data();
  const double upx = up[0], upy = up[1], upz = up[2];
  const double wx = w[0], wy = w[1], wz = w[2];
  const double Ux = U[0], Uy = U[1], Uz = U[2];
  // A local result: stores the compiler knows cannot touch the mesh, so
  // that the loop vectorises.
  double local[kStraddleBlock];
  for (int i = 0; i < count; ++i) {
    const int e = start + i;
    const double c0 = cx[e], c1 = cy[e], c2 = cz[e];
    const double ux = Ux + (wy * c2 - wz * c1);
    const double uy = Uy + (wz * c0 - wx * c2);
    const double uz = Uz + (wx * c1 - wy * c0);
    const double n_up =
        (uy * c2 - uz * c1) * upx + (uz * c0 - ux * c2) * upy + (ux * c1 - uy * c0) * upz;
    local[i] = n_up * n_up - LiftStraddleWidth2(mesh, e, U, w, up);
  }
  std::copy(local, local + count, excess);
}

// The band test is one vectorised pass over the cells; the few cells inside
// then do the rest (lift_weight_band.h).
AEROFIT_TARGET_CLONES_FLATTEN
void AccumulateLiftWeightJacobian(const ElementMesh& mesh, const Vec3<double>& U,
                                  const Vec3<double>& w, const Vec3<double>& up,
                                  LiftWeightJacobian* jacobian) {
  const int n = static_cast<int>(mesh.size());
  // The cells in the band, listed without a branch per cell.
  std::vector<int> band(static_cast<size_t>(n) + 1);
  int in_band = 0;
  {
    constexpr int kBlock = kStraddleBlock;
    double excess[kBlock];  // n_up^2 - D^2: negative inside the band
    for (int start = 0; start < n; start += kBlock) {
      const int count = std::min(kBlock, n - start);
      StraddleExcess(mesh, start, count, U, w, up, excess);
      for (int i = 0; i < count; ++i) {
        band[in_band] = start + i;
        in_band += excess[i] < 0.0;
      }
    }
  }
  jacobian->setZero();
  lift_weight_band::AccumulateBandWeightJacobian(mesh, U, w, up, band.data(), in_band, jacobian);
}

}  // namespace aerofit
