#pragma once
/// The robot a command runs on: the built-in PUMA 560, or a robot file (--robot FILE).

#include <cstddef>
#include <string>

#include "vssga/sim/robot_model.hpp"

namespace vssga::app {

/// Reads and validates a robot file; an empty path gives the built-in PUMA 560.
/// Throws core::InputError naming the file for an unreadable file or a bad field.
[[nodiscard]] sim::RobotModel load_robot(const std::string& path);

/// Largest file read_text_file accepts by default (a checkpoint of the largest run is far
/// below it); hand-written inputs use kMaxInputFileBytes.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{4} << 30;
/// Largest configuration or robot file: far above any real one, and /dev/zero ends quickly.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{16} << 20;

/// Reads a whole text file; throws core::InputError naming `argument` and the path for a
/// missing or unreadable file, a directory, a read error, or more than `max_bytes` bytes.
[[nodiscard]] std::string read_text_file(const std::string& path, const std::string& argument,
                                         std::size_t max_bytes = kMaxTextFileBytes);

}  // namespace vssga::app
