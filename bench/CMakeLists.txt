# Google Benchmark binaries. Run from a Release build (the default preset); see bench/README.md.
function(vssga_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark vssga::options)
endfunction()
