add_library(vssga_core STATIC
  src/atomic_file.cpp
  src/batch_evaluator.cpp
  src/contained_problem.cpp
  src/error.cpp
  src/evaluation_rendezvous.cpp
  src/rng_streams.cpp
  src/statistics.cpp
)
add_library(vssga::core ALIAS vssga_core)
target_include_directories(vssga_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# TBB is PRIVATE: only src/batch_evaluator.cpp sees it; the public headers are TBB-free.
target_link_libraries(vssga_core PUBLIC fmt::fmt vssga::options PRIVATE TBB::tbb)
