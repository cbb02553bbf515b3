add_library(vssga_sim STATIC
  src/robot_model.cpp
  src/puma560.cpp
  src/robot_json.cpp
  src/kinematics.cpp
  src/dynamics.cpp
  src/state_dynamics.cpp
  src/inverse_kinematics.cpp
  src/trajectory.cpp
  src/controller.cpp
  src/condition_bound.cpp
  src/servo_loop.cpp
  src/simulator.cpp
  src/lanes_sse2.cpp
  src/lanes_avx2.cpp
  src/lanes_avx512.cpp
)
# The lane units, one per instruction set, picked at run time (Simulator::run_batch). Each
# has its own kernel namespace, so their inline code never mixes (sim/src/kernel_types.hxx).
# -ffp-contract=off (vssga::options) holds for all: no FMA, so lane k == scalar bit for bit.
# -fno-math-errno lets sqrt compile to the vector instruction (sqrt of a negative number is
# NaN either way; nothing here reads errno).
set_source_files_properties(src/lanes_sse2.cpp src/lanes_avx2.cpp src/lanes_avx512.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Wno-psabi")
if(NOT VSSGA_FLAVOUR STREQUAL "native")
  set_source_files_properties(src/lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS
    "-fno-math-errno;-Wno-psabi;-mavx2")
  set_source_files_properties(src/lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-fno-math-errno;-Wno-psabi;-mavx512f")
endif()
add_library(vssga::sim ALIAS vssga_sim)
target_include_directories(vssga_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vssga_sim PUBLIC vssga::core Eigen3::Eigen vssga::options
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

# The PUMA 560 robot file: the parameters compiled into sim::puma560(), as the file that
# `--robot` users copy and edit (sim/data/README.md). Installed beside the binary's data.
install(FILES data/puma560.json data/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/vssga)
