# The aerofit command line: main.cc plus one cmd_*.cc per subcommand, which
# registers itself (tools/command.h).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cc)
# The video commands and benchmarks (track, render, calibrate, video; the
# tracker's benchmark) are the files that include a vision header: a build
# without the vision library (AEROFIT_BUILD_VISION=OFF) leaves them out and
# has every other subcommand.
set(video_command_sources)
foreach(file ${command_sources} ${bench_sources})
  file(STRINGS ${file} vision_includes REGEX "^#include \"aerofit/vision/")
  if(vision_includes)
    if(file IN_LIST command_sources)
      list(REMOVE_ITEM command_sources ${file})
      list(APPEND video_command_sources ${file})
    elseif(NOT TARGET aerofit_vision)
      list(REMOVE_ITEM bench_sources ${file})
    endif()
  endif()
endforeach()
if(NOT TARGET aerofit_vision)
  set(video_command_sources)
endif()

# Start-up (docs/ARCHITECTURE.md, "The program and its start-up"): a
# process's start is mostly the loading of its shared libraries. OpenCV's
# video and image modules pull in some 220 (FFmpeg, GStreamer, GDAL...), a
# quarter of a second; Ceres some 17 (glog, SuiteSparse, LAPACK, ATLAS,
# gfortran...), about 5 ms of CPU; PLplot 12, about 2 ms (docs/PERFORMANCE.md,
# "Start-up"). So the program is
# three, each a superset of the one before, and each executes the next in its
# own place (same arguments) for a subcommand it has not:
#   aerofit        simulate, static, import, --version, --help: neither
#                  Ceres nor OpenCV;
#   aerofit-fit    and the commands that fit (reproduce, fit, compare, plan,
#                  invariance): Ceres;
#   aerofit-video  and the video ones (track, video, render, calibrate):
#                  Ceres and all of OpenCV.
# None links PLplot: the figures are drawn by the module aerofit-plot.so
# (support/plot.cc), which support/plot_module.cc loads at the first figure.
# Subcommand names follow their files (cmd_NAME.cc); the commands of
# `aerofit` are listed here, the video ones are those that include a vision
# header, the rest are aerofit-fit's. Each command is compiled once; the
# helpers of support/ are a static library, so a program links those its
# commands call (a Ceres call in a command of `aerofit` fails its link).
set(light_command_names simulate static import)
set(light_command_sources)
foreach(name ${light_command_names})
  list(APPEND light_command_sources ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${name}.cc)
endforeach()
set(fit_command_sources ${command_sources})
list(REMOVE_ITEM fit_command_sources ${light_command_sources})
function(command_names out)
  set(names)
  foreach(file ${ARGN})
    get_filename_component(stem ${file} NAME_WE)
    string(REGEX REPLACE "^cmd_" "" name ${stem})
    list(APPEND names ${name})
  endforeach()
  list(JOIN names " " names)
  set(${out} "${names}" PARENT_SCOPE)
endfunction()
command_names(fit_command_names ${fit_command_sources})
command_names(video_command_names ${video_command_sources})

# Where a program finds the next one and the plot module: beside itself
# (this build tree), else in libexec/aerofit relative to its own directory
# (the install, where aerofit is in bin and the others in libexec/aerofit).
include(GNUInstallDirs)
set(libexec_dir ${CMAKE_INSTALL_LIBEXECDIR}/aerofit)
file(RELATIVE_PATH libexec_relative ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${libexec_dir})
set(program_definitions AEROFIT_LIBEXEC_RELATIVE="${libexec_relative}"
                        AEROFIT_PLOT_MODULE="aerofit-plot.so")

# Each program compiles support/observation_files.cc itself: with vision's
# reader of OpenCV camera files (aerofit-video), without OpenCV (aerofit-fit;
# `aerofit` reads no observation file).
set(observation_files ${CMAKE_CURRENT_SOURCE_DIR}/support/observation_files.cc)
set(plot_module_source ${CMAKE_CURRENT_SOURCE_DIR}/support/plot.cc)
list(REMOVE_ITEM support_sources ${observation_files} ${plot_module_source})
add_library(aerofit_tool_support STATIC ${support_sources})
# Never a unity build: each program links only the objects its commands call.
set_target_properties(aerofit_tool_support PROPERTIES UNITY_BUILD OFF)
target_include_directories(aerofit_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aerofit_tool_support PUBLIC aerofit::core aerofit::camera aerofit::fit
                                                  CLI11::CLI11 ${CMAKE_DL_LIBS} aerofit_options)
target_compile_definitions(aerofit_tool_support PRIVATE ${program_definitions})
add_library(aerofit_light_commands OBJECT ${light_command_sources})
target_link_libraries(aerofit_light_commands PUBLIC aerofit_tool_support)
add_library(aerofit_fit_commands OBJECT ${fit_command_sources})
target_link_libraries(aerofit_fit_commands PUBLIC aerofit_tool_support)

add_library(aerofit_plot MODULE ${plot_module_source})
set_target_properties(aerofit_plot PROPERTIES OUTPUT_NAME aerofit-plot PREFIX "" SUFFIX ".so"
                                              CXX_VISIBILITY_PRESET hidden)
target_include_directories(aerofit_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Its copy of core's atomic files stays its own.
target_link_libraries(aerofit_plot PRIVATE aerofit::core PkgConfig::PLPLOT aerofit_options
                                           $<$<CXX_COMPILER_ID:GNU,Clang>:-Wl,--exclude-libs,ALL>)
install(TARGETS aerofit_plot LIBRARY DESTINATION ${libexec_dir})

add_executable(aerofit_fit_program main.cc ${observation_files})
set_target_properties(aerofit_fit_program PROPERTIES OUTPUT_NAME aerofit-fit)
target_link_libraries(aerofit_fit_program PRIVATE aerofit_light_commands aerofit_fit_commands)
target_link_options(aerofit_fit_program PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:LINKER:--as-needed>)
install(TARGETS aerofit_fit_program RUNTIME DESTINATION ${libexec_dir})

add_executable(aerofit main.cc)
target_link_libraries(aerofit PRIVATE aerofit_light_commands)
target_link_options(aerofit PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:LINKER:--as-needed>)
target_compile_definitions(aerofit PRIVATE AEROFIT_FIT_PROGRAM="aerofit-fit"
                                           AEROFIT_FIT_COMMANDS="${fit_command_names}")
# Building the program builds them all.
add_dependencies(aerofit aerofit_fit_program aerofit_plot)

if(video_command_sources)
  add_executable(aerofit_video main.cc ${observation_files} ${video_command_sources})
  set_target_properties(aerofit_video PROPERTIES OUTPUT_NAME aerofit-video)
  target_link_libraries(aerofit_video PRIVATE aerofit_light_commands aerofit_fit_commands
                                              aerofit::vision)
  # Whether this program reads OpenCV's camera files (support/observation_files.cc).
  target_compile_definitions(aerofit_video PRIVATE AEROFIT_WITH_VISION=1)
  foreach(program aerofit aerofit_fit_program)
    target_compile_definitions(${program} PRIVATE AEROFIT_VIDEO_PROGRAM="aerofit-video"
                                                  AEROFIT_VIDEO_COMMANDS="${video_command_names}")
  endforeach()
  add_dependencies(aerofit aerofit_video)
  install(TARGETS aerofit_video RUNTIME DESTINATION ${libexec_dir})
endif()
target_compile_definitions(aerofit_fit_program PRIVATE AEROFIT_WITH_VISION=0)

if(bench_sources)
  add_executable(aerofit_bench ${bench_sources})
  target_link_libraries(aerofit_bench PRIVATE aerofit::core aerofit::camera aerofit::fit
                        Ceres::ceres benchmark::benchmark benchmark::benchmark_main aerofit_options)
  target_compile_definitions(aerofit_bench PRIVATE AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Each benchmark file keeps its own helpers (timers, cases); the
  # sanitized unity build (tools/run_tests.sh) does not build them.
  set_target_properties(aerofit_bench PROPERTIES UNITY_BUILD OFF)
  if(TARGET aerofit_vision)
    target_link_libraries(aerofit_bench PRIVATE aerofit::vision)
  endif()
endif()
