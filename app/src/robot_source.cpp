#include "robot_source.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/robot_json.hpp"

namespace vssga::app {

std::string read_text_file(const std::string& path, const std::string& argument) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw core::InputError(argument, "a readable file",
                           fmt::format("\"{}\" ({})", path, std::strerror(errno)));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

sim::RobotModel load_robot(const std::string& path) {
  if (path.empty()) return sim::puma560();
  const std::string text = read_text_file(path, "--robot");
  try {
    return sim::robot_model_from_json(text);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("--robot {}: {}", path, e.what()));
  }
}

}  // namespace vssga::app
