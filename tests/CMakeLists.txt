include(GoogleTest)

# One test program per library; every *_test.cc of its folder goes in it,
# but those named after EXCLUDE.
#   aerofit_test_program(NAME FOLDER LIBRARY... [EXCLUDE FILE...])
function(aerofit_test_program name folder)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "EXCLUDE")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  foreach(file ${arg_EXCLUDE})
    list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${file})
  endforeach()
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main
                                        aerofit_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AEROFIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    AEROFIT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    AEROFIT_WITH_VISION=$<TARGET_EXISTS:aerofit_vision>)
  # ctest -j starts tests in descending COST: the command-line and vision
  # programs hold the long tests (the README guide, clips, the soak), which
  # should not be left to run alone at the end.
  set(cost 1)
  if(DEFINED AEROFIT_TEST_COST_${name})
    set(cost ${AEROFIT_TEST_COST_${name}})
  endif()
  # The headers every test file of the program parses (GoogleTest, Eigen,
  # nlohmann-json, and Ceres or OpenCV where the program uses them), once
  # per program instead of once per file: about 3 s of each file's compile,
  # and the suite is compiled twice in CI (Release and the sanitizers).
  set(pch <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp> <string> <vector>)
  if(DEFINED AEROFIT_TEST_PCH_${name})
    list(APPEND pch ${AEROFIT_TEST_PCH_${name}})
  endif()
  target_precompile_headers(${name} PRIVATE ${pch})
  # Not in the sanitized unity build (tools/run_tests.sh): each test file
  # keeps its own helpers and constants, and the precompiled headers already
  # save what a unity build would on them.
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 COST ${cost})
endfunction()
set(AEROFIT_TEST_PCH_core_tests <ceres/jet.h>)
set(AEROFIT_TEST_PCH_camera_tests <ceres/jet.h>)
set(AEROFIT_TEST_PCH_fit_tests <ceres/ceres.h>)
set(AEROFIT_TEST_PCH_vision_tests <opencv2/core.hpp>)
set(AEROFIT_TEST_COST_tools_tests 30)
set(AEROFIT_TEST_COST_vision_tests 20)
set(AEROFIT_TEST_COST_fit_tests 10)

aerofit_test_program(core_tests core aerofit::core Ceres::ceres)
# Ceres only for ceres::Jet (a header): the camera library links none.
aerofit_test_program(camera_tests camera aerofit::camera aerofit::core Ceres::ceres)
aerofit_test_program(fit_tests fit aerofit::fit aerofit::camera aerofit::core)
if(TARGET aerofit_vision)
  aerofit_test_program(vision_tests vision aerofit::vision aerofit::fit aerofit::camera aerofit::core)
endif()
if(AEROFIT_BUILD_TOOLS)
  # Command-line tests run the real aerofit program. Without the vision
  # library the program has no video commands, and the tests made of them
  # are left out (the soak and the help examples leave out their video
  # cases themselves, by AEROFIT_WITH_VISION).
  set(vision_cli_tests)
  if(NOT TARGET aerofit_vision)
    set(vision_cli_tests EXCLUDE vision_cli_test.cc video_fit_cli_test.cc video_command_cli_test.cc
                                 cli_fuzz_regression_test.cc readme_guide_test.cc)
  endif()
  aerofit_test_program(tools_tests tools aerofit::core ${vision_cli_tests})
  if(TARGET tools_tests)
    add_dependencies(tools_tests aerofit)
    target_compile_definitions(tools_tests PRIVATE AEROFIT_EXE="$<TARGET_FILE:aerofit>")
  endif()
endif()

# A downstream project built against the installed package
# (tests/consumer/run.sh): this build's install, with the components it has
# (fit and vision, or fit alone, then checked to link no OpenCV and to refuse
# the vision component).
add_test(NAME PackageConsumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh installed ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(PackageConsumer PROPERTIES TIMEOUT 600 COST 30)
# And, when this build has vision, a second build of the libraries alone
# with AEROFIT_BUILD_VISION=OFF (in BUILD/consumer-novision, kept between
# runs; ccache if present), installed, for a consumer of COMPONENTS fit.
# Not under the sanitizers: it tests the package, not memory, and would
# build the libraries a third time.
if(TARGET aerofit_vision AND NOT AEROFIT_SANITIZE)
  add_test(NAME PackageConsumerWithoutVision
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh without-vision
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER}
                   ${CMAKE_BUILD_TYPE})
  set_tests_properties(PackageConsumerWithoutVision PROPERTIES TIMEOUT 1800 COST 100)
endif()
