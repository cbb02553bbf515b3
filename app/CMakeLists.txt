# The command-line tool. app_lib holds everything but main() so tests can drive the commands.
add_library(vssga_app STATIC
  src/cli_values.cpp
  src/robot_source.cpp
  src/command_dynamics.cpp
  src/command_simulate.cpp
  src/simulation_setup.cpp
  src/tracking_report.cpp
  src/plots.cpp
  src/output_directory.cpp
  src/gain_tuning_problem.cpp
  src/tune_config.cpp
  src/checkpoint.cpp
  src/tune_outputs.cpp
  src/tune_runner.cpp
  src/command_tune.cpp
  src/command_verify.cpp
)
add_library(vssga::app ALIAS vssga_app)
target_include_directories(vssga_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vssga_app PUBLIC vssga::sim vssga::ga vssga::core CLI11::CLI11
  nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus spdlog::spdlog fmt::fmt vssga::options)

add_executable(vssga src/main.cpp)
target_link_libraries(vssga PRIVATE vssga::app)
target_compile_definitions(vssga_app PRIVATE VSSGA_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden")
