# One doctest executable per module; each links only the module it tests.
function(vssga_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} doctest::doctest vssga::options)
  target_compile_definitions(${name} PRIVATE
    VSSGA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    VSSGA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  doctest_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

add_subdirectory(sim)
add_subdirectory(core)
add_subdirectory(ga)
add_subdirectory(app)
