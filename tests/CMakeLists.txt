# One doctest executable per module; each links only the module it tests.
# TSAN marks a suite that exercises our own concurrency: the tsan test preset runs only those
# (label "tsan"; why: docs/RELIABILITY.md).
function(vssga_add_test_suite name)
  cmake_parse_arguments(ARG "TSAN" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} doctest::doctest vssga::options)
  # Helpers shared by several suites (support/).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    VSSGA_ROBOT_FILE="${PROJECT_SOURCE_DIR}/sim/data/puma560.json"
    VSSGA_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    VSSGA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  if(VSSGA_SANITIZE)
    target_sources(${name} PRIVATE ${VSSGA_SANITIZER_DEFAULTS})
  endif()
  # One label at most: doctest_discover_tests flattens list-valued properties.
  set(_properties)
  if(ARG_TSAN)
    set(_properties PROPERTIES LABELS tsan)
  endif()
  doctest_discover_tests(${name} TEST_PREFIX "${name}: " ${_properties})
endfunction()

add_subdirectory(sim)
add_subdirectory(core)
add_subdirectory(ga)
add_subdirectory(app)
add_subdirectory(cli)
if(VSSGA_PAGMO)
  add_subdirectory(baselines)
endif()
add_subdirectory(fuzz)

# The Python module's pytest files (tests/python), one CTest test per file, run by Debian's
# interpreter on the built tree (PYTHONPATH) against the built command line (VSSGA_BIN).
if(VSSGA_PYTHON)
  file(GLOB _vssga_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(_test IN LISTS _vssga_python_tests)
    get_filename_component(_name ${_test} NAME_WE)
    add_test(NAME "python: ${_name}"
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_test}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties("python: ${_name}" PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/app/python;VSSGA_BIN=$<TARGET_FILE:vssga>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
