#include "vssga/app/io/output_directory.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "vssga/app/io/path_text.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {

namespace {

/// Empty, or holding only what a vssga killed at its very start leaves (the lock file and
/// temporary files, never read): such a directory is treated as empty.
bool holds_nothing_written(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != layout::kLock && !core::is_temporary_file_name(name)) return false;
  }
  return !ec;
}

}  // namespace

std::filesystem::path prepare_output_directory(const std::string& path, const std::string& argument,
                                               bool allow_existing) {
  namespace fs = std::filesystem;
  require_non_empty_path(path, argument);
  const fs::path dir(path);
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    // ENAMETOOLONG, ELOOP, EACCES on a parent, ...: say which.
    throw core::InputError(argument, "a directory that can be created",
                           fmt::format("{} ({})", quoted_path(path), ec.message()));
  }
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) {
      throw core::InputError(argument, "a directory",
                             fmt::format("{} is a file", quoted_path(path)));
    }
    if (!allow_existing && !holds_nothing_written(dir)) {
      throw core::InputError(argument, "a new or empty directory (or --force to overwrite)",
                             fmt::format("{} already exists", quoted_path(path)));
    }
  } else if (!fs::create_directories(dir, ec) || ec) {
    throw core::InputError(argument, "a directory that can be created",
                           fmt::format("{} ({})", quoted_path(path), ec.message()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw core::InputError(
        argument, "a writable directory",
        fmt::format("{} ({})", quoted_path(path), std::system_category().message(errno)));
  }
  return dir;
}

std::filesystem::path create_unique_directory(const std::filesystem::path& parent,
                                              const std::string& stem,
                                              const std::string& argument) {
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);  // an error shows in the mkdir below
  // A bound, so that a directory where mkdir always says EEXIST cannot loop for ever.
  constexpr int kMaxSuffix = 100000;
  for (int suffix = 1; suffix <= kMaxSuffix; ++suffix) {
    const std::filesystem::path path =
        parent / (suffix == 1 ? stem : fmt::format("{}-{}", stem, suffix));
    if (::mkdir(path.c_str(), 0777) == 0) return path;
    if (errno != EEXIST) {
      throw core::InputError(argument, "a directory that can be created",
                             fmt::format("{} ({})", quoted_path(path.string()),
                                         std::system_category().message(errno)));
    }
  }
  throw core::InputError(
      argument, "a name not taken yet",
      fmt::format("{} and {} more taken", quoted_path((parent / stem).string()), kMaxSuffix - 1));
}

DirectoryLock::DirectoryLock(const std::filesystem::path& dir, const std::string& argument,
                             const char* lock_name, const char* kind) {
  const std::filesystem::path path = dir / lock_name;
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    throw core::InputError(
        argument, "a directory where vssga can create its lock file",
        fmt::format("\"{}\" ({})", path.string(), std::system_category().message(errno)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error == ENOLCK || error == EOPNOTSUPP || error == ENOSYS) return;  // no locks here
    ::close(fd_);
    fd_ = -1;
    throw core::InputError(argument, fmt::format("a {} that no other vssga process is using", kind),
                           fmt::format("\"{}\" is locked by a running vssga ({})", dir.string(),
                                       std::system_category().message(error)));
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace vssga::app
