# The fit library: observations, residuals, the Ceres problem, covariance,
# invariance tests, importers. It needs the camera model (camera/), not
# vision/: no OpenCV.
add_library(aerofit_fit
  src/ballparks.cc
  src/bootstrap.cc
  src/bounded_solve.cc
  src/cached_cost_function.cc
  src/classical_estimate.cc
  src/clip_fit.cc
  src/arrow_normal_matrix.cc
  src/covariance_matrix.cc
  src/covariance_report.cc
  src/design.cc
  src/design_sweep.cc
  src/fit.cc
  src/fit_problem.cc
  src/fit_report.cc
  src/flight_instances.cc
  src/free_parameters.cc
  src/identifiability.cc
  src/parameter_block.cc
  src/nuisance_polish.cc
  src/per_flight.cc
  src/law_candidates.cc
  src/law_comparison.cc
  src/law_curves.cc
  src/plan.cc
  src/robust_reweighting.cc
  src/sandwich_covariance.cc
  src/scene_fact_residual.cc
  src/spin_prior_residual.cc
  src/static_fit.cc
  src/report_format.cc
  src/static_observations.cc
  src/invariance.cc
  src/statistics.cc
  src/tracker_sigma.cc
  src/launch_parameters.cc
  src/observations.cc
  src/import_util.cc
  src/import_spindoe.cc
  src/import_statcast.cc
  src/import_tracker.cc
)
add_library(aerofit::fit ALIAS aerofit_fit)
set_target_properties(aerofit_fit PROPERTIES EXPORT_NAME fit OUTPUT_NAME aerofit_fit)
target_include_directories(aerofit_fit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(aerofit_fit PUBLIC cxx_std_20)
target_link_libraries(aerofit_fit
  PUBLIC aerofit::camera aerofit::core Ceres::ceres
  PRIVATE $<BUILD_INTERFACE:aerofit_options> $<BUILD_INTERFACE:Boost::headers>)

# In a unity build (the sanitized one, tools/run_tests.sh) the readers that
# `aerofit` links are batched apart from the code that solves: a program
# links whole objects of this archive, and `aerofit` must pull in no Ceres
# (docs/ARCHITECTURE.md, "The program and its start-up"). The rest goes in
# batches of about eight files, as CMake's default batches would.
set(fit_reader_sources src/ballparks.cc src/import_util.cc src/import_spindoe.cc
                       src/import_statcast.cc src/import_tracker.cc src/report_format.cc)
get_target_property(fit_sources aerofit_fit SOURCES)
set_target_properties(aerofit_fit PROPERTIES UNITY_BUILD_MODE GROUP)
set(batch 0)
set(in_batch 0)
foreach(source ${fit_sources})
  if(source IN_LIST fit_reader_sources)
    set_source_files_properties(${source} PROPERTIES UNITY_GROUP readers)
  elseif(source STREQUAL "src/flight_instances.cc")
    # The Jet flights are the longest compile of the library: a batch of their own.
    set_source_files_properties(${source} PROPERTIES UNITY_GROUP flights)
  else()
    set_source_files_properties(${source} PROPERTIES UNITY_GROUP solve_${batch})
    math(EXPR in_batch "${in_batch} + 1")
    if(in_batch EQUAL 8)
      math(EXPR batch "${batch} + 1")
      set(in_batch 0)
    endif()
  endif()
endforeach()
