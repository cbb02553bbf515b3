# Google Benchmark binaries. Run from a Release build (the default preset); see bench/README.md.
function(vssga_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark vssga::options)
endfunction()

set(_dynamics_sources bench_dynamics.cpp)
if(orocos_kdl_FOUND)
  list(APPEND _dynamics_sources bench_dynamics_kdl.cpp)
endif()
vssga_add_benchmark(bench_dynamics SOURCES ${_dynamics_sources} LIBS vssga::sim)
if(orocos_kdl_FOUND)
  target_include_directories(bench_dynamics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_dynamics PRIVATE ${orocos_kdl_LIBRARIES})
  message(STATUS "bench_dynamics: KDL comparison enabled")
endif()
vssga_add_benchmark(bench_engine SOURCES bench_engine.cpp LIBS vssga::ga)

vssga_add_benchmark(bench_simulation SOURCES bench_simulation.cpp LIBS vssga::sim)

vssga_add_benchmark(bench_tune SOURCES bench_tune.cpp LIBS vssga::app)
vssga_add_benchmark(bench_checkpoint SOURCES bench_checkpoint.cpp LIBS vssga::app)

# The SIMD layer of issue 10 measured (bench/README.md): the kernels on the project's lane type,
# std::experimental::simd and xsimd. Built when libxsimd-dev is there (an optional measurement,
# like KDL for bench_dynamics); compiled like sim/src/lanes_avx2.cpp.
# Debian's xsimdConfig.cmake asks to link an xtl library that does not exist: only the headers
# are used, so look for them instead.
find_path(VSSGA_XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
if(VSSGA_XSIMD_INCLUDE_DIR AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  vssga_add_benchmark(bench_simd_layer SOURCES bench_simd_layer.cpp LIBS vssga::sim)
  target_include_directories(bench_simd_layer PRIVATE ${PROJECT_SOURCE_DIR}/sim/src
                                                      ${CMAKE_CURRENT_SOURCE_DIR}
                                                      ${VSSGA_XSIMD_INCLUDE_DIR})
  target_compile_options(bench_simd_layer PRIVATE -mavx2 -fno-math-errno -Wno-psabi)
  message(STATUS "bench_simd_layer: SIMD layer comparison enabled (xsimd headers in ${VSSGA_XSIMD_INCLUDE_DIR})")
endif()
