#include "robot_source.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/robot_json.hpp"

namespace vssga::app {

std::string read_text_file(const std::string& path, const std::string& argument,
                           std::size_t max_bytes) {
  // A directory opens fine as a stream and then reads as empty: name it instead of letting a
  // parser complain about an empty document.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw core::InputError(argument, "a readable file", fmt::format("\"{}\" (a directory)", path));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw core::InputError(argument, "a readable file",
                           fmt::format("\"{}\" ({})", path, std::strerror(errno)));
  }
  // Chunked, with a cap: a special file (/dev/zero, a FIFO) must not be read forever.
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      throw core::InputError(argument, fmt::format("a file of at most {} bytes", max_bytes),
                             fmt::format("\"{}\" (larger)", path));
    }
  }
  if (in.bad()) {
    throw core::InputError(argument, "a readable file", fmt::format("\"{}\" (read error)", path));
  }
  return text;
}

sim::RobotModel load_robot(const std::string& path) {
  if (path.empty()) return sim::puma560();
  const std::string text = read_text_file(path, "--robot", kMaxInputFileBytes);
  try {
    return sim::robot_model_from_json(text);
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("--robot {}: {}", path, e.what()));
  }
}

}  // namespace vssga::app
