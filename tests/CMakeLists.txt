include(GoogleTest)

# One test program per library; every *_test.cc of its folder goes in it.
function(aerofit_test_program name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main aerofit_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AEROFIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    AEROFIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # ctest -j starts tests in descending COST: the command-line and vision
  # programs hold the long tests (the README guide, clips, the soak), which
  # should not be left to run alone at the end.
  set(cost 1)
  if(DEFINED AEROFIT_TEST_COST_${name})
    set(cost ${AEROFIT_TEST_COST_${name}})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 COST ${cost})
endfunction()
set(AEROFIT_TEST_COST_tools_tests 30)
set(AEROFIT_TEST_COST_vision_tests 20)
set(AEROFIT_TEST_COST_fit_tests 10)

aerofit_test_program(core_tests core aerofit::core Ceres::ceres)
if(TARGET aerofit_fit)
  aerofit_test_program(fit_tests fit aerofit::fit aerofit::core)
endif()
if(TARGET aerofit_vision)
  aerofit_test_program(vision_tests vision aerofit::vision aerofit::core)
endif()
if(AEROFIT_BUILD_TOOLS)
  # Command-line tests run the real aerofit program.
  aerofit_test_program(tools_tests tools aerofit::core)
  if(TARGET tools_tests)
    add_dependencies(tools_tests aerofit)
    target_compile_definitions(tools_tests PRIVATE AEROFIT_EXE="$<TARGET_FILE:aerofit>")
  endif()
endif()

# A downstream project built against the installed package.
add_test(NAME PackageConsumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(PackageConsumer PROPERTIES TIMEOUT 600 COST 30)
