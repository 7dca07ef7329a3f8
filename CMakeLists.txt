# dem2d: a 2D discrete-element engine for dense granular flows.
cmake_minimum_required(VERSION 3.25)
project(dem2d VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DEM2D_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(DEM2D_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DEM2D_BUILD_TESTS "Build the doctest suite and the driver tests" ON)
option(DEM2D_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)

# Every dependency comes from Debian's packages (scripts/install_deps.sh).
find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian's xsimd exports a link to the target "xtl" without finding it
find_package(xtl REQUIRED)
find_package(xsimd REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
if(DEM2D_BUILD_TESTS)
  find_package(doctest REQUIRED)
endif()
if(DEM2D_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Project-wide compile options: portable code (no -march=native), and no FP
# contraction so that a SIMD lane computes exactly what the scalar code does.
# -fno-math-errno: nothing reads errno, and without it every std::sqrt carries a test and
# a library call for a negative argument; the values are the same (sqrt is correctly rounded
# either way, and no other function changes), so results stay bitwise.
add_library(dem2d_options INTERFACE)
target_compile_options(dem2d_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off -fno-math-errno
  $<$<BOOL:${DEM2D_WARNINGS_AS_ERRORS}>:-Werror>)

# version.hpp: the commit being built (rewritten only when it changes), for the libraries that report it
set(DEM2D_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(dem2d_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DINPUT=${CMAKE_SOURCE_DIR}/drivers/version.hpp.in -DOUTPUT=${DEM2D_GENERATED_DIR}/version.hpp
          -P ${CMAKE_SOURCE_DIR}/drivers/write_version.cmake
  BYPRODUCTS ${DEM2D_GENERATED_DIR}/version.hpp
  COMMENT "version.hpp: the commit being built")

# the layers, each a folder and a library, dependencies pointing one way (ARCHITECTURE.md):
# core <- kernels <- engine <- io <- scenes <- profile <- run, campaign <- drivers; analysis on core
add_subdirectory(core)
add_subdirectory(kernels)
add_subdirectory(analysis)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(scenes)
add_subdirectory(profile)
add_subdirectory(run)
add_subdirectory(campaign)
add_subdirectory(drivers)

enable_testing()
if(DEM2D_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DEM2D_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(DEM2D_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
