// The double element loop: element_loops.h's generic loop, instantiated once
// per instruction set (target_clones.h), and for the cell-average lift a
// loop over vectors of cells that skips the band's width where no cell of
// the vector can be in the band.
#include "aerofit/core/element_loops.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "target_clones.h"

#if AEROFIT_HAVE_TARGET_CLONES
#include <immintrin.h>
#endif

namespace aerofit {
namespace {

AEROFIT_TARGET_CLONES_FLATTEN
void GenericLoopDouble(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                       const Vec3<double>& up, bool with_lift, LiftSign lift_sign,
                       ElementSums<double>* sums) {
  AccumulateElements<double>(mesh, U, w, up, with_lift, sums, lift_sign);
}

#if AEROFIT_HAVE_TARGET_CLONES

// The band's width bounded cheaply: D^2 = A/4 |g_perp|^2 with g = a + M c
// (StraddleGradient) is at most A/4 (|a| + |M| |c|)^2 <= ka A + kc A |c|^2
// (|M| the largest eigenvalue's modulus), with ka = (1 + t) |a|^2 / 4 and
// kc = (1 + 1/t) |M|^2 / 4 for any t > 0 (t = |M| r / |a|, r^2 =
// max_centroid2, makes it tight at |c| = r). A
// cell with n_up^2 above that plus `degenerate` is outside its band and
// has a defined lift direction and up side (|n|^2 <= |u|^2 |c|^2, |u| <= |U|
// + |w| r, n_up^2 <= |n|^2 |up|^2), so that its cell-average weight is the
// one formula LiftWeightOverNorm takes outside the band. The factor 1 +
// 1e-12 covers the rounding of the computed M, D^2 and |n|^2 (a few 1e-16).
struct OutsideBand {
  OutsideBand(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
              const Vec3<double>& up, const StraddleGradient<double>& g) {
    constexpr double r2 = kDegenerateRatio * kDegenerateRatio;
    constexpr double margin = 1.0 + 1e-12;
    // |M|: w up^T + up w^T has eigenvalues up.w +- |up||w| and 0.
    const double m = up.norm() * w.norm() + std::abs(up.dot(w));
    const double m2 = m * m;
    const double a2 = g.a0 * g.a0 + g.a1 * g.a1 + g.a2 * g.a2;
    const double r = std::sqrt(mesh.max_centroid2);
    const double quarter = kCellAverageBand * kCellAverageBand * margin;
    const double a = std::sqrt(a2), mr = m * r;
    if (a > 0.0 && mr > 0.0) {
      ka = quarter * (1.0 + mr / a) * a2;
      kc = quarter * (1.0 + a / mr) * m2;
    } else {
      ka = quarter * a2;
      kc = quarter * m2;
    }
    const double smax = U.norm() + w.norm() * r;
    degenerate = margin * r2 * smax * smax * mesh.max_centroid2 * std::max(1.0, up.squaredNorm());
  }
  double ka, kc, degenerate;
};

// One version per instruction set (element_loops_simd.inc), picked once at
// run time, each without reassociation: its sums are in vector lanes as
// written, and its products in the order GCC gave the generic loop's (so
// that the sums are the same to the last bit). The inline functions they call from Eigen and the
// standard library are already instantiated above, by GenericLoopDouble, outside the target regions
// (a baseline caller must not link an AVX-512 copy).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#pragma GCC push_options
#pragma GCC optimize("no-associative-math")
#pragma GCC target("arch=x86-64-v4")
#define AEROFIT_SIMD_W 8
#define AEROFIT_SIMD_NS simd_v4
#include "element_loops_simd.inc"
#undef AEROFIT_SIMD_NS
#undef AEROFIT_SIMD_W
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC optimize("no-associative-math")
#pragma GCC target("arch=x86-64-v3")
#define AEROFIT_SIMD_W 4
#define AEROFIT_SIMD_NS simd_v3
#include "element_loops_simd.inc"
#undef AEROFIT_SIMD_NS
#undef AEROFIT_SIMD_W
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC optimize("no-associative-math")
#define AEROFIT_SIMD_W 2
#define AEROFIT_SIMD_NS simd_base
#include "element_loops_simd.inc"
#undef AEROFIT_SIMD_NS
#undef AEROFIT_SIMD_W
#pragma GCC pop_options
#pragma GCC diagnostic pop

using CellAverageLoopFn = void (*)(const ElementMesh&, const Vec3<double>&, const Vec3<double>&,
                                   const Vec3<double>&, ElementSums<double>*);
CellAverageLoopFn PickCellAverageLoop() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return simd_v4::CellAverageLoop;
  if (__builtin_cpu_supports("x86-64-v3")) return simd_v3::CellAverageLoop;
  return simd_base::CellAverageLoop;
}

#endif  // AEROFIT_HAVE_TARGET_CLONES

}  // namespace

void AccumulateElementsDouble(const ElementMesh& mesh, const Vec3<double>& U, const Vec3<double>& w,
                              const Vec3<double>& up, bool with_lift, LiftSign lift_sign,
                              ElementSums<double>* sums) {
#if AEROFIT_HAVE_TARGET_CLONES
  if (with_lift && lift_sign == LiftSign::kCellAverage &&
      mesh.area_centroid2.size() == mesh.size()) {
    static const CellAverageLoopFn loop = PickCellAverageLoop();
    loop(mesh, U, w, up, sums);
    return;
  }
#endif
  GenericLoopDouble(mesh, U, w, up, with_lift, lift_sign, sums);
}

}  // namespace aerofit
