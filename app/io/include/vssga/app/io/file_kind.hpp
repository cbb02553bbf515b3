#pragma once
/// What a path found where a regular file (or a directory) was expected is, in the words of
/// every message that refuses it: "a symbolic link", "a FIFO", "a character device", ...

#include <sys/types.h>

#include <filesystem>

namespace vssga::app {

/// "a file" (regular), "a directory", "a symbolic link", "a FIFO", "a socket", "a block
/// device", "a character device", "missing", or "not a regular file" for anything else.
[[nodiscard]] const char* kind_of(std::filesystem::file_type type) noexcept;

/// kind_of of a stat(2) st_mode.
[[nodiscard]] const char* kind_of_mode(mode_t mode) noexcept;

}  // namespace vssga::app
