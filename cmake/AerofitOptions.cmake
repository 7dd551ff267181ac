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
if(AEROFIT_SANITIZE)
  target_compile_options(aerofit_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(aerofit_options INTERFACE -fsanitize=address,undefined)
endif()
