#include "vssga/app/tune/robot_source.hpp"

#include <fmt/format.h>

#include "vssga/app/io/text_file.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/robot_json.hpp"

namespace vssga::app {

sim::RobotModel load_robot(const std::string& path) {
  if (path.empty()) return sim::puma560();
  const std::string text = read_text_file(path, "--robot", kMaxInputFileBytes);
  try {
    return sim::robot_model_from_json(text);
  } catch (const core::InputError& e) {
    throw e.with_context(fmt::format("--robot {}", path));
  }
}

}  // namespace vssga::app
