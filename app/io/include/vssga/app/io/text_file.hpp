#pragma once
/// Reading a whole text file that a user named, with the checks that make any path safe to
/// give: an empty path, a directory, a FIFO, a device or a socket is refused by name before
/// anything is read (a FIFO would block, /dev/zero would never end), and so is a file larger
/// than the limit of its kind, from its size on disk, before it is read.

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace vssga::app {

/// Largest hand-written input: a configuration, sweep or robot file, a results table. Far
/// above any real one.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{16} << 20;
/// Largest file that vssga writes and reads back (a checkpoint of the largest run, a
/// history): bounded by TuneConfig::kMaxEvaluations, far below this.
inline constexpr std::size_t kMaxRunFileBytes = std::size_t{2} << 30;

/// The bytes of the regular file at `path` (symlinks followed). Throws core::InputError
/// naming `argument` and the path, with what was found: an empty path, a missing or
/// unreadable file, a directory or another non-regular file, a file over `max_bytes`, or a
/// read error.
[[nodiscard]] std::string read_text_file(const std::string& path, const std::string& argument,
                                         std::size_t max_bytes);

/// Calls `on_line(line, number)` for each non-empty line of the regular file at `path`
/// (without its "\n" or "\r\n"; `number` counts from 1, empty lines included), reading the
/// file in pieces so that memory does not grow with its size: the checks of read_text_file,
/// and a line over `max_line_bytes` is refused naming "<path>:<line>". What `on_line` throws
/// ends the reading.
void for_each_line(const std::string& path, const std::string& argument, std::size_t max_bytes,
                   std::size_t max_line_bytes,
                   const std::function<void(std::string_view line, std::size_t number)>& on_line);

/// Throws core::InputError naming `argument` when `path` is empty: an empty argument is a
/// mistake (a variable that expanded to nothing), never "use the default".
void require_non_empty_path(const std::string& path, const std::string& argument);

}  // namespace vssga::app
