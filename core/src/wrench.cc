#include "aerofit/core/wrench.h"

namespace aerofit {

// The double element loop, compiled for AVX-512, AVX2 and baseline x86-64 and
// chosen at load time (GCC function multi-versioning). `flatten` inlines the
// generic loop into each clone so that each is vectorised for its target.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(AEROFIT_NO_TARGET_CLONES) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"),
               flatten))
#endif
void AccumulateElementsDouble(const ElementMesh& mesh, const Vec3<double>& U,
                              const Vec3<double>& w, const Vec3<double>& up,
                              bool with_lift, ElementSums<double>* sums) {
  AccumulateElements<double>(mesh, U, w, up, with_lift, sums);
}

}  // namespace aerofit
