#pragma once
/// Creating the directory a command writes into, with a clear error when it cannot.

#include <filesystem>
#include <string>

namespace vssga::app {

/// Creates `path` (and parents). An existing non-empty directory is accepted only when
/// `allow_existing`; otherwise core::InputError naming `argument` suggests --force. A path
/// that exists as a file, or that cannot be created or written, is refused naming the reason.
std::filesystem::path prepare_output_directory(const std::string& path, const std::string& argument,
                                               bool allow_existing);

/// Creates a new directory `parent`/`stem`, or, when that exists, the first of `stem`-2,
/// `stem`-3, ... that does not, each tried with one mkdir: mkdir is atomic, so processes that
/// start at once never get the same directory (a default output directory named by the time
/// alone collided for runs started in one second). `parent` is created if need be. Throws
/// core::InputError naming `argument` when a directory cannot be created there.
std::filesystem::path create_unique_directory(const std::filesystem::path& parent,
                                              const std::string& stem, const std::string& argument);

/// An exclusive advisory lock (flock) on "<dir>/<lock_name>" (layout::kLock for a run
/// directory, layout::kSweepLock for a sweep directory), held for the object's lifetime,
/// so that two processes never run in one directory at once (they would remove each other's
/// temporary files and race on the checkpoint). The kernel drops the lock when the process
/// dies, kill -9 included, so a stale lock file never blocks a resume; the file stays.
/// Throws core::InputError naming `argument` when another process holds the lock. Where the
/// file system has no locks (ENOLCK, EOPNOTSUPP) the run goes on unlocked.
class DirectoryLock {
 public:
  /// `kind` names the directory in the message ("run directory", "sweep directory").
  DirectoryLock(const std::filesystem::path& dir, const std::string& argument,
                const char* lock_name, const char* kind);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace vssga::app
