# The pagmo baselines (issue 12): built only with the baselines room (VSSGA_PAGMO).
vssga_add_test_suite(test_baselines
  SOURCES main.cpp test_baselines.cpp
  LIBS vssga::app_baselines vssga::app_tune vssga::app_sweep nlohmann_json::nlohmann_json fmt::fmt)
