// GCC function multi-versioning for the element loops (MODEL.md section 11):
// a function so marked is compiled for AVX-512 (x86-64-v4), AVX2 (v3) and
// baseline x86-64, and the version the CPU runs is chosen at load time.
// `_FLATTEN` also inlines everything the function calls into each clone, so
// that the generic loops it calls are vectorised for that clone's target.
// Off for other compilers and CPUs, under AddressSanitizer, and with
// -DAEROFIT_NO_TARGET_CLONES. AEROFIT_HAVE_TARGET_CLONES says which
// (element_loops.cc picks its own versions the same way).
#ifndef AEROFIT_CORE_SRC_TARGET_CLONES_H_
#define AEROFIT_CORE_SRC_TARGET_CLONES_H_

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(AEROFIT_NO_TARGET_CLONES) && !defined(__SANITIZE_ADDRESS__)
#define AEROFIT_HAVE_TARGET_CLONES 1
#define AEROFIT_TARGET_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define AEROFIT_TARGET_CLONES_FLATTEN \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), flatten))
#else
#define AEROFIT_HAVE_TARGET_CLONES 0
#define AEROFIT_TARGET_CLONES
#define AEROFIT_TARGET_CLONES_FLATTEN
#endif

#endif  // AEROFIT_CORE_SRC_TARGET_CLONES_H_
