# The vision library: cameras, video, tracking, rendering, calibration.
# It uses core/ (the renderer flies the model) and OpenCV; never fit/.
file(GLOB vision_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(aerofit_vision ${vision_sources})
add_library(aerofit::vision ALIAS aerofit_vision)
set_target_properties(aerofit_vision PROPERTIES EXPORT_NAME vision OUTPUT_NAME aerofit_vision)
target_include_directories(aerofit_vision PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(aerofit_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_features(aerofit_vision PUBLIC cxx_std_20)
target_link_libraries(aerofit_vision
  PUBLIC aerofit::core ${OpenCV_LIBS}
  PRIVATE $<BUILD_INTERFACE:aerofit_options>)
