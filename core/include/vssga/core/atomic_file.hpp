#pragma once
/// All-or-nothing file output for results and checkpoints.

#include <filesystem>
#include <string_view>

namespace vssga::core {

/// Replaces `path` with `content` so that a reader (or a crash) sees either the old file or the
/// complete new one, never a partial write.
///
/// Writes a temporary sibling "<name>.tmp-<pid>", checks every write and the close (ENOSPC,
/// EIO, ...), fsyncs it, then renames it over `path` (atomic on POSIX within one file system)
/// and fsyncs the directory. The parent directory must exist.
/// Throws InputError naming `path` and the system's error text on any failure; the temporary
/// file is removed and the old `path`, if any, is left untouched.
/// Thread-safety: distinct paths may be written concurrently; one path from one process at a
/// time (the temporary name is per process).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace vssga::core
