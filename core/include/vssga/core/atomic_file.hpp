#pragma once
/// All-or-nothing file output for results and checkpoints.

#include <filesystem>
#include <span>
#include <string_view>

namespace vssga::core {

/// Replaces `path` with `content` so that a reader (or a crash) sees either the old file or the
/// complete new one, never a partial write.
///
/// Writes a hidden temporary sibling ".<name>.tmp-<pid>", checks every write and the close (ENOSPC,
/// EIO, ...), fsyncs it, then renames it over `path` (atomic on POSIX within one file system)
/// and fsyncs the directory. The parent directory must exist.
/// Throws InputError naming `path` and the system's error text on any failure; the temporary
/// file is removed and the old `path`, if any, is left untouched.
/// Thread-safety: distinct paths may be written concurrently; one path from one process at a
/// time (the temporary name is per process).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// The same, for content given as consecutive parts (written one after the other), so that a
/// large file assembled from pieces need not be copied into one string first.
void write_file_atomically(const std::filesystem::path& path,
                           std::span<const std::string_view> parts);

/// True for the name of a temporary file that write_file_atomically (or a plot renderer
/// following the same convention) may leave behind when the process is killed mid-write:
/// ".<name>.tmp-<digits>".
[[nodiscard]] bool is_temporary_file_name(std::string_view file_name) noexcept;

/// Removes every temporary file (is_temporary_file_name) directly inside `dir`, returning how
/// many were removed. For a directory this process owns exclusively (e.g. under a lock):
/// another live writer's temporary file would be removed too. Errors are ignored (a file that
/// cannot be removed stays; it is never read).
std::size_t remove_temporary_files(const std::filesystem::path& dir) noexcept;

}  // namespace vssga::core
