add_executable(vssga
  src/main.cpp
)
target_link_libraries(vssga PRIVATE vssga::sim vssga::ga vssga::core CLI11::CLI11
  nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt vssga::options)
