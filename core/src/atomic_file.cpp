#include "vssga/core/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <system_error>

#include "vssga/core/error.hpp"

namespace vssga::core {
namespace {

/// std::system_category().message is the thread-safe spelling of strerror.
[[noreturn]] void fail(const std::filesystem::path& path, std::string_view step, int error) {
  throw InputError(fmt::format("cannot write '{}': {} failed: {}", path.string(), step,
                               std::system_category().message(error)));
}

/// Closes the descriptor and unlinks the temporary file unless `release()` was called, so every
/// early exit (exception included) cleans up.
class TempFile {
 public:
  TempFile(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  [[nodiscard]] int fd() const { return fd_; }
  /// Closes explicitly, returning 0 or the errno of close (which can report a deferred ENOSPC).
  int close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0 ? 0 : errno;
  }
  void release() { released_ = true; }

 private:
  std::filesystem::path path_;
  int fd_;
  bool released_ = false;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(path, std::span<const std::string_view>(&content, 1));
}

void write_file_atomically(const std::filesystem::path& path,
                           std::span<const std::string_view> parts) {
  if (!path.has_filename()) fail(path, "naming the file", EISDIR);
  // A hidden sibling ".<name>.vssga-tmp-<pid>": a crash can leave one behind, and the pattern
  // lets a resume recognise (and remove) it without mistaking it for a result, or another
  // program's file for it.
  const std::filesystem::path temp_path =
      path.parent_path() / temporary_name_for(path.filename().string());

  const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, fmt::format("creating '{}'", temp_path.string()), errno);
  TempFile temp(temp_path, fd);

  for (const std::string_view content : parts) {
    const char* data = content.data();
    std::size_t left = content.size();
    while (left > 0) {
      const ssize_t written = ::write(temp.fd(), data, left);
      if (written < 0) {
        if (errno == EINTR) continue;
        fail(path, "write", errno);
      }
      if (written == 0) fail(path, "write", EIO);  // no progress and no error: do not spin
      data += written;
      left -= static_cast<std::size_t>(written);
    }
  }
  if (::fsync(temp.fd()) != 0) fail(path, "fsync", errno);
  if (const int error = temp.close(); error != 0) fail(path, "close", error);
  if (::rename(temp_path.c_str(), path.c_str()) != 0) fail(path, "rename", errno);
  temp.release();

  // Make the rename itself durable. The new content is already in place and complete, so a
  // failure here (some file systems refuse fsync on directories) is not worth an error.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  if (const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir_fd >= 0) {
    (void)::fsync(dir_fd);
    ::close(dir_fd);
  }
}

namespace {
constexpr std::string_view kTemporaryMarker = ".vssga-tmp-";
}  // namespace

std::string temporary_name_for(std::string_view name) {
  return fmt::format(".{}{}{}", name, kTemporaryMarker, ::getpid());
}

bool is_temporary_file_name(std::string_view name) noexcept {
  const std::size_t marker = name.rfind(kTemporaryMarker);
  if (name.size() < 2 || name.front() != '.' || marker == std::string_view::npos || marker < 2) {
    return false;
  }
  const std::string_view digits = name.substr(marker + kTemporaryMarker.size());
  return !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
}

std::size_t remove_temporary_files(const std::filesystem::path& dir) noexcept {
  std::size_t removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code entry_ec;
    if (is_temporary_file_name(it->path().filename().string()) && it->is_regular_file(entry_ec) &&
        std::filesystem::remove(it->path(), entry_ec)) {
      ++removed;
    }
  }
  return removed;
}

}  // namespace vssga::core
