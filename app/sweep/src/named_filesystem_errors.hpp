#pragma once
// Filesystem errors of the sweep directory and of merge, named (private to the sweep room).

#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "vssga/core/error.hpp"

namespace vssga::app {

/// Runs `f`, turning a std::filesystem::filesystem_error (a full disk, a permission, a path of
/// the wrong kind) into core::InputError naming `argument` and the path: an environment fault,
/// exit 2, not the "bug" status with a raw "filesystem error: ..." line.
template <class F>
void named_filesystem_errors(const std::string& argument, F&& f) {
  try {
    f();
  } catch (const std::filesystem::filesystem_error& e) {
    throw core::InputError(argument, "paths that can be read and written",
                           fmt::format("\"{}\" ({})", e.path1().string(), e.code().message()));
  }
}

}  // namespace vssga::app
