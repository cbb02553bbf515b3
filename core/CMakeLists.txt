add_library(vssga_core STATIC
  src/error.cpp
)
add_library(vssga::core ALIAS vssga_core)
target_include_directories(vssga_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vssga_core PUBLIC fmt::fmt vssga::options PRIVATE TBB::tbb)
