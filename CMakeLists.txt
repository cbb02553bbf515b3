cmake_minimum_required(VERSION 3.25)
project(vssga VERSION 0.1.0 DESCRIPTION "Variable-search-space GA gain tuning of a PUMA560 RAC servo" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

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

# Sanitizers (presets asan-ubsan and tsan; docs/RELIABILITY.md). Applied to every target, the
# tests included, so a report points into our code wherever it comes from. Errors abort
# (-fno-sanitize-recover): a sanitizer finding always fails the test that provoked it.
set(VSSGA_SANITIZE "" CACHE STRING
  "Sanitizers, comma-separated: empty (none), 'address,undefined' or 'thread'")
if(VSSGA_SANITIZE)
  string(REPLACE "," ";" _vssga_sanitizers "${VSSGA_SANITIZE}")
  foreach(_s IN LISTS _vssga_sanitizers)
    if(NOT _s MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "VSSGA_SANITIZE: unknown sanitizer '${_s}' (address, undefined, thread)")
    endif()
  endforeach()
  if("thread" IN_LIST _vssga_sanitizers AND "address" IN_LIST _vssga_sanitizers)
    message(FATAL_ERROR "VSSGA_SANITIZE: thread and address cannot be combined")
  endif()
  set(_vssga_sanitize_flags -fsanitize=${VSSGA_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  if("undefined" IN_LIST _vssga_sanitizers)
    # GCC leaves these out of 'undefined'; a double -> integer conversion out of range is UB.
    # (Division by zero in floating point is IEEE arithmetic here, not a bug: not enabled.)
    list(APPEND _vssga_sanitize_flags -fsanitize=float-cast-overflow)
  endif()
  add_compile_options(${_vssga_sanitize_flags})
  add_link_options(${_vssga_sanitize_flags})
  # Runtime options (exit code 66, halt on error, TSan suppressions) are compiled into every
  # executable: tests/sanitizer_defaults.cpp, added below and in tests/CMakeLists.txt.
  set(VSSGA_SANITIZER_DEFAULTS ${PROJECT_SOURCE_DIR}/tests/sanitizer_defaults.cpp)
  target_compile_definitions(vssga_options INTERFACE
    VSSGA_TSAN_SUPPRESSIONS="${PROJECT_SOURCE_DIR}/tests/tsan.supp")
  message(STATUS "vssga: sanitizers ${VSSGA_SANITIZE}")
endif()

# libFuzzer targets (tests/fuzz, clang only): the libraries get coverage instrumentation and
# AddressSanitizer + UndefinedBehaviorSanitizer, the targets link libFuzzer's main.
option(VSSGA_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(VSSGA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VSSGA_FUZZ needs clang (e.g. cmake --preset fuzz); found ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(VSSGA_SANITIZE)
    message(FATAL_ERROR "VSSGA_FUZZ brings its own sanitizers; leave VSSGA_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)

# The Python module (app/python, `import vssga`): built when the interpreter with NumPy and its
# headers and pybind11 are found. Debian's /usr/bin/python3 is preferred: a pyenv or venv
# interpreter earlier on PATH usually lacks NumPy. The module is a shared library that links
# the static libraries, so they are compiled position-independent when it is built (no change
# to the results: -fPIC does not touch floating-point code generation).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the vssga module")
endif()
find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND AND Python3_NumPy_FOUND)
  # Only now: without a Python3 already found, pybind11 runs its own interpreter search.
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(_vssga_python_default ON)
else()
  set(_vssga_python_default OFF)
endif()
option(VSSGA_PYTHON "Build the Python module (pybind11, python3-dev, python3-numpy)"
  ${_vssga_python_default})
if(VSSGA_PYTHON)
  if(NOT _vssga_python_default)
    message(FATAL_ERROR "VSSGA_PYTHON=ON needs Python 3 with NumPy and development headers and "
      "pybind11 (Debian: python3-dev python3-numpy pybind11-dev)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  message(STATUS "vssga: Python module enabled (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "vssga: Python module disabled (VSSGA_PYTHON=OFF, or Python/NumPy/pybind11 not found)")
endif()

add_subdirectory(core)
add_subdirectory(sim)
if("address" IN_LIST _vssga_sanitizers)
  # The simulation kernels are fixed-size Eigen arithmetic on the stack, no heap in the step
  # loop, and they are what every test runs millions of times. They keep ASan's heap, global
  # and stack-overflow checks and UBSan, but not the scope and return tracking of stack
  # objects, which alone make a simulation 3 times slower again (docs/RELIABILITY.md).
  target_compile_options(vssga_sim PRIVATE -fno-sanitize-address-use-after-scope
    --param=asan-use-after-return=0)
endif()
add_subdirectory(ga)
add_subdirectory(app)
if(VSSGA_PYTHON)
  add_subdirectory(app/python)
endif()
if(VSSGA_SANITIZE)
  target_sources(vssga PRIVATE ${VSSGA_SANITIZER_DEFAULTS})
endif()

if(VSSGA_BUILD_TESTS)
  find_package(doctest REQUIRED)
  include(CTest)
  include(doctest)
  add_subdirectory(tests)
endif()

if(VSSGA_FUZZ AND NOT VSSGA_BUILD_TESTS)
  add_subdirectory(tests/fuzz)  # otherwise tests/CMakeLists.txt adds it (with its replay suite)
endif()

if(VSSGA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  find_package(orocos_kdl QUIET)
  add_subdirectory(bench)
endif()
