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

# vssga sweep / report (issue 5): sweep files, runner, statistics and report.
target_sources(vssga_app PRIVATE
  src/csv_text.cpp
  src/sweep_spec.cpp
  src/sweep_runner.cpp
  src/command_sweep.cpp
  src/sweep_report.cpp
  src/mann_whitney.cpp
  src/quantiles.cpp
)

# MPI sweeps (mpirun -np N vssga sweep ...): built when MPI (Debian's OpenMPI) is found.
find_package(MPI QUIET COMPONENTS CXX)
option(VSSGA_MPI "Build the MPI sweep driver (needs MPI, e.g. libopenmpi-dev)" ${MPI_CXX_FOUND})
if(VSSGA_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(vssga_app PRIVATE src/sweep_mpi.cpp)
  target_link_libraries(vssga_app PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vssga_app PUBLIC VSSGA_HAVE_MPI=1)
  message(STATUS "vssga: MPI sweeps enabled (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "vssga: MPI sweeps disabled (VSSGA_MPI=OFF or no MPI found)")
endif()
