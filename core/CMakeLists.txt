add_library(aerofit_core
  src/air.cc
  src/atomic_file.cc
  src/body.cc
  src/classical_coefficients.cc
  src/coefficient_law.cc
  src/coefficients.cc
  src/element_jacobian.cc
  src/element_loops.cc
  src/element_mesh.cc
  src/flight.cc
  src/json_input.cc
  src/lift_weight_jacobian.cc
  src/mass_properties.cc
  src/mesh_file.cc
  src/published_table.cc
  src/scenario.cc
  src/superellipsoid_mesh.cc
  src/triangle_mesh.cc
  src/wind_tunnel.cc
)
add_library(aerofit::core ALIAS aerofit_core)
# The element loops are sums over cells. Without reassociation GCC vectorises
# them with in-order reductions: every lane of every sum is folded into a
# scalar on every iteration (408 scalar adds per 8 cells in the lift
# Jacobian), 5 times slower than summing in vector lanes. Only the order of
# the additions changes (no finite-math or reciprocal assumptions); the fast
# paths are tested against the generic loop to 1e-11.
set_source_files_properties(src/element_loops.cc src/element_jacobian.cc src/lift_weight_jacobian.cc
  PROPERTIES COMPILE_OPTIONS
  "-fassociative-math;-fno-signed-zeros;-fno-trapping-math")
set_target_properties(aerofit_core PROPERTIES EXPORT_NAME core OUTPUT_NAME aerofit_core)
target_include_directories(aerofit_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(aerofit_core PUBLIC cxx_std_20)
target_link_libraries(aerofit_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:aerofit_options>)
