add_library(vssga_sim STATIC
  src/robot_model.cpp
  src/puma560.cpp
  src/robot_json.cpp
  src/kinematics.cpp
  src/dynamics.cpp
  src/inverse_kinematics.cpp
  src/trajectory.cpp
  src/controller.cpp
  src/simulator.cpp
)
add_library(vssga::sim ALIAS vssga_sim)
target_include_directories(vssga_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vssga_sim PUBLIC vssga::core Eigen3::Eigen vssga::options
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

# The PUMA 560 robot file: the parameters compiled into sim::puma560(), as the file that
# `--robot` users copy and edit (sim/data/README.md). Installed beside the binary's data.
install(FILES data/puma560.json data/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/vssga)
