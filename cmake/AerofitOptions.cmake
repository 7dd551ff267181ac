# Per-target compile options shared by every aerofit target (no global flags).
add_library(aerofit_options INTERFACE)
target_compile_features(aerofit_options INTERFACE cxx_std_20)
# -fno-math-errno lets GCC vectorise sqrt in the element loop; it changes no
# result (MODEL.md section 11).
target_compile_options(aerofit_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -fno-math-errno>)
if(AEROFIT_NATIVE)
  target_compile_options(aerofit_options INTERFACE -march=native)
endif()
# Sanitizers: every aerofit library, test program and tool links
# aerofit_options, so they are all instrumented. Third-party libraries (Ceres,
# OpenCV, PLplot) are not, which ASan tolerates.
if(AEROFIT_SANITIZE OR AEROFIT_BUILD_FUZZERS)
  target_compile_options(aerofit_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(aerofit_options INTERFACE -fsanitize=address,undefined)
endif()
# libFuzzer (clang only): coverage instrumentation for every aerofit target;
# the fuzz targets themselves link -fsanitize=fuzzer (fuzz/CMakeLists.txt).
if(AEROFIT_BUILD_FUZZERS)
  target_compile_options(aerofit_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
