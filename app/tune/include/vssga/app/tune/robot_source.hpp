#pragma once
/// The robot a command runs on: the built-in PUMA 560, or a robot file (--robot FILE).

#include <cstddef>
#include <string>

#include "vssga/sim/robot_model.hpp"

namespace vssga::app {

/// Reads and validates a robot file; an empty path gives the built-in PUMA 560.
/// Throws core::InputError naming the file for an unreadable file or a bad field.
[[nodiscard]] sim::RobotModel load_robot(const std::string& path);

}  // namespace vssga::app
