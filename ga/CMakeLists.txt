add_library(vssga_ga STATIC
  src/placeholder.cpp
)
add_library(vssga::ga ALIAS vssga_ga)
target_include_directories(vssga_ga PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vssga_ga PUBLIC vssga::core)
