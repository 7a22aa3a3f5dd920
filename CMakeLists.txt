cmake_minimum_required(VERSION 3.25)
project(meniscus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MENISCUS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MENISCUS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MENISCUS_NATIVE "Tune for the build machine (-march=native)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# The git revision goes into every summary.json and VTU header (provenance).
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE MENISCUS_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MENISCUS_GIT_REVISION)
  set(MENISCUS_GIT_REVISION "unknown")
endif()

add_subdirectory(src)
add_subdirectory(app)
if(MENISCUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MENISCUS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
