#include "output_directory.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <system_error>

#include "vssga/core/error.hpp"

namespace vssga::app {

std::filesystem::path prepare_output_directory(const std::string& path,
                                               const std::string& argument, bool allow_existing) {
  namespace fs = std::filesystem;
  const fs::path dir(path);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw core::InputError(argument, "a directory", fmt::format("\"{}\" is a file", path));
    }
    if (!allow_existing && !fs::is_empty(dir, ec)) {
      throw core::InputError(argument, "a new or empty directory (or --force to overwrite)",
                             fmt::format("\"{}\" already exists", path));
    }
  } else if (!fs::create_directories(dir, ec) || ec) {
    throw core::InputError(argument, "a directory that can be created",
                           fmt::format("\"{}\" ({})", path, ec.message()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw core::InputError(argument, "a writable directory",
                           fmt::format("\"{}\" (permission denied)", path));
  }
  return dir;
}

}  // namespace vssga::app
