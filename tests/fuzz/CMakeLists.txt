# Fuzz targets of the parsers of user input (fuzz_targets.hpp). Two builds of the same code:
# - always, with the tests: test_fuzz replays corpus/ and regressions/ (any compiler);
# - with -DVSSGA_FUZZ=ON (clang, preset "fuzz"): one libFuzzer binary per target,
#   run by scripts/fuzz.sh (CI: 60 s each).
set(_fuzz_sources fuzz_support.cpp fuzz_tune_config.cpp fuzz_robot_file.cpp fuzz_checkpoint.cpp
  fuzz_cli_values.cpp)
add_library(vssga_fuzz_targets STATIC ${_fuzz_sources})
# The parsers live in the app rooms (tune: configuration, checkpoint, robot source; cli: value
# lists); linking the rooms, not a hand-made list of their sources, keeps the fuzz build in
# step with the code.
target_link_libraries(vssga_fuzz_targets PUBLIC vssga::app vssga::options)
target_compile_definitions(vssga_fuzz_targets PUBLIC VSSGA_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(VSSGA_BUILD_TESTS)
  vssga_add_test_suite(test_fuzz SOURCES main.cpp test_fuzz_replay.cpp LIBS vssga_fuzz_targets)
endif()

if(VSSGA_FUZZ)
  foreach(_target tune_config robot_file checkpoint cli_values)
    add_executable(fuzz_${_target} fuzz_main.cpp)
    target_link_libraries(fuzz_${_target} PRIVATE vssga_fuzz_targets)
    target_compile_definitions(fuzz_${_target} PRIVATE VSSGA_FUZZ_TARGET=${_target})
    target_link_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
