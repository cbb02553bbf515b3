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
