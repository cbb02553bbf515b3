add_library(vssga_ga STATIC
  src/encoding.cpp
  src/ga_config.cpp
  src/ga_state.cpp
  src/genetic_algorithm.cpp
  src/genome.cpp
  src/operators.cpp
  src/search_space.cpp
  src/stagnation_monitor.cpp
)
add_library(vssga::ga ALIAS vssga_ga)
target_include_directories(vssga_ga PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# ga depends on core only (no TBB, no sim): it optimises any core::EvaluationProblem.
target_link_libraries(vssga_ga PUBLIC vssga::core)
