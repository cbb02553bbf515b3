cmake_minimum_required(VERSION 3.25)
project(vssga VERSION 0.1.0 DESCRIPTION "Variable-search-space GA gain tuning of a PUMA560 RAC servo" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Build flavour. "portable" (default) targets baseline x86-64 and forbids FMA contraction, so a
# given toolchain produces bit-identical results on every x86-64 machine: tests and golden files
# rely on it. "native" adds -march=native for speed; its results may differ in the last bits.
set(VSSGA_FLAVOUR "portable" CACHE STRING "Build flavour: portable or native")
set_property(CACHE VSSGA_FLAVOUR PROPERTY STRINGS portable native)
option(VSSGA_BUILD_TESTS "Build the doctest suites" ON)
option(VSSGA_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(VSSGA_WERROR "Treat warnings as errors" OFF)

add_library(vssga_options INTERFACE)
add_library(vssga::options ALIAS vssga_options)
target_compile_options(vssga_options INTERFACE -Wall -Wextra -ffp-contract=off
  $<$<CONFIG:Release>:-O3>)
if(VSSGA_FLAVOUR STREQUAL "native")
  target_compile_options(vssga_options INTERFACE -march=native)
elseif(NOT VSSGA_FLAVOUR STREQUAL "portable")
  message(FATAL_ERROR "VSSGA_FLAVOUR must be 'portable' or 'native', got '${VSSGA_FLAVOUR}'")
endif()
if(VSSGA_WERROR)
  target_compile_options(vssga_options INTERFACE -Werror)
endif()
target_compile_definitions(vssga_options INTERFACE VSSGA_FLAVOUR_NAME="${VSSGA_FLAVOUR}"
  VSSGA_VERSION_STRING="${PROJECT_VERSION}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(ga)
add_subdirectory(app)

if(VSSGA_BUILD_TESTS)
  find_package(doctest REQUIRED)
  include(CTest)
  include(doctest)
  add_subdirectory(tests)
endif()

if(VSSGA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  find_package(orocos_kdl QUIET)
  add_subdirectory(bench)
endif()
