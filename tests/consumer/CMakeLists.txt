# A downstream project: find the installed aerofit and fit with it.
cmake_minimum_required(VERSION 3.20)
project(aerofit_consumer LANGUAGES CXX)
find_package(aerofit 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE aerofit::fit)
