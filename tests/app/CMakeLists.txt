vssga_add_test_suite(test_app
  SOURCES
    main.cpp
    app_test_support.cpp
    test_tune_determinism.cpp
    test_tune_config.cpp
    test_checkpoint.cpp
    test_cli_values.cpp
  LIBS vssga::app)
target_compile_definitions(test_app PRIVATE VSSGA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../golden")
