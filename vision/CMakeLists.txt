# The vision library: video, tracking, rendering, calibration, and OpenCV's
# camera files. It uses camera/ (the camera model and the track format),
# core/ (the renderer flies the model) and OpenCV; never fit/. Built with
# AEROFIT_BUILD_VISION (the default).
add_library(aerofit_vision
  src/arcs.cc
  src/backdrop.cc
  src/background_model.cc
  src/blob_detector.cc
  src/calibration.cc
  src/camera_file.cc
  src/camera_geometry.cc
  src/colour_model.cc
  src/edge_radius.cc
  src/ground_truth.cc
  src/huge_pages.cc
  src/kalman_filter.cc
  src/object_shape.cc
  src/overlay.cc
  src/progress_bar.cc
  src/renderer.cc
  src/track_noise.cc
  src/tracker.cc
  src/video_sink.cc
  src/video_source.cc
)
add_library(aerofit::vision ALIAS aerofit_vision)
# The edge fit's shape and the chroma's residuals are computed for AVX-512
# as well (edge_radius.cc, blob_detector.cc), which has FMA: no contraction,
# so that every target gives the same doubles.
set_source_files_properties(src/edge_radius.cc src/blob_detector.cc PROPERTIES COMPILE_OPTIONS
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
set_target_properties(aerofit_vision PROPERTIES EXPORT_NAME vision OUTPUT_NAME aerofit_vision)
target_include_directories(aerofit_vision PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(aerofit_vision PUBLIC cxx_std_20)
target_link_libraries(aerofit_vision
  PUBLIC aerofit::camera aerofit::core ${OpenCV_LIBS}
  PRIVATE $<BUILD_INTERFACE:aerofit_options>)
