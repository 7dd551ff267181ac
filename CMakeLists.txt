cmake_minimum_required(VERSION 3.20)
project(aerofit VERSION 0.1.0 LANGUAGES CXX)

# Tests, tools and benchmarks build by default only when aerofit is the
# top-level project, so that add_subdirectory()/FetchContent users get just the
# libraries.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(AEROFIT_TOP_LEVEL ON)
else()
  set(AEROFIT_TOP_LEVEL OFF)
endif()
option(AEROFIT_BUILD_TESTS "Build the test suite" ${AEROFIT_TOP_LEVEL})
option(AEROFIT_BUILD_TOOLS "Build the aerofit command line and benchmarks" ${AEROFIT_TOP_LEVEL})
option(AEROFIT_NATIVE "Compile for this machine's CPU (-march=native); the default build runs on any x86-64" OFF)
option(AEROFIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio imgcodecs calib3d video)

include(cmake/AerofitOptions.cmake)

add_subdirectory(core)
add_subdirectory(vision)
add_subdirectory(fit)

if(AEROFIT_BUILD_TOOLS)
  find_package(CLI11 2 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
  find_package(benchmark REQUIRED)
  add_subdirectory(tools)
endif()

if(AEROFIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
