# The vssga binary as a user runs it: bad inputs (exit status and message), signals, kill -9
# and resume, full disks, unwritable directories. test_cli spawns $<TARGET_FILE:vssga>.
vssga_add_test_suite(test_cli
  SOURCES
    main.cpp
    cli_driver.cpp
    test_cli_inputs.cpp
    test_cli_faults.cpp
    test_cli_hostile.cpp
    test_cli_plots.cpp
    test_cli_servo.cpp
    test_cli_numbers.cpp
    test_cli_environment.cpp
    test_cli_stop.cpp
    test_cli_outputs.cpp
  LIBS vssga::app nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus fmt::fmt)
target_compile_definitions(test_cli PRIVATE VSSGA_BINARY="$<TARGET_FILE:vssga>"
  VSSGA_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden")
if(VSSGA_SANITIZE)
  target_compile_definitions(test_cli PRIVATE VSSGA_SANITIZED=1)
endif()
add_dependencies(test_cli vssga)
if(VSSGA_PAGMO)
  # The pagmo baselines through the binary, as a user runs them: the plugin next to it.
  target_compile_definitions(test_cli PRIVATE VSSGA_HAVE_PAGMO=1)
  add_dependencies(test_cli vssga_baselines)
endif()
