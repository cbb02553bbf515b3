#pragma once
/// All-or-nothing file output for results and checkpoints.

#include <filesystem>
#include <span>
#include <string_view>

namespace vssga::core {

/// Replaces `path` with `content` so that a reader (or a crash) sees either the old file or the
/// complete new one, never a partial write.
///
/// Writes a hidden temporary sibling ".<name>.vssga-tmp-<pid>" (temporary_name_for), checks
/// every write and the close (ENOSPC,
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

/// The name of this process's temporary sibling of a file (or directory) called `name`:
/// ".<name>.vssga-tmp-<pid>". Every temporary that vssga writes is named so (results,
/// checkpoints, plots, a merge's run directories): the marker is vssga's own, so that removing
/// leftovers never touches another program's ".x.tmp-123".
[[nodiscard]] std::string temporary_name_for(std::string_view name);

/// True for the name of a temporary file that vssga may leave behind when it is killed
/// mid-write (temporary_name_for): ".<name>.vssga-tmp-<digits>", and nothing else.
[[nodiscard]] bool is_temporary_file_name(std::string_view file_name) noexcept;

/// Removes every temporary file of vssga's (is_temporary_file_name) directly inside `dir`,
/// returning how many were removed; any other file stays, whatever its name. For a directory
/// this process owns exclusively (e.g. under a lock): another live vssga's temporary file
/// would be removed too. Errors are ignored (a file that cannot be removed stays; it is never
/// read).
std::size_t remove_temporary_files(const std::filesystem::path& dir) noexcept;

}  // namespace vssga::core
