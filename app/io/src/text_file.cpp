#include "vssga/app/io/text_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "vssga/app/io/file_descriptor.hpp"
#include "vssga/app/io/file_kind.hpp"
#include "vssga/app/io/path_text.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {

void require_non_empty_path(const std::string& path, const std::string& argument) {
  if (path.empty()) throw core::InputError(argument, "a path", "an empty string");
}

std::string read_text_file(const std::string& path, const std::string& argument,
                           std::size_t max_bytes) {
  require_non_empty_path(path, argument);
  const std::string shown = quoted_path(path);
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; the kind is checked on
  // the open descriptor, so nothing can be swapped in between the check and the read.
  const FileDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (!file.is_open()) {
    throw core::InputError(argument, "a readable file",
                           fmt::format("{} ({})", shown, std::system_category().message(errno)));
  }
  struct stat info {};
  if (::fstat(file.get(), &info) != 0) {
    throw core::InputError(argument, "a readable file",
                           fmt::format("{} ({})", shown, std::system_category().message(errno)));
  }
  if (!S_ISREG(info.st_mode)) {
    throw core::InputError(argument, "a regular file",
                           fmt::format("{} ({})", shown, kind_of_mode(info.st_mode)));
  }
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) {
    throw core::InputError(argument, fmt::format("a file of at most {} bytes", max_bytes),
                           fmt::format("{} ({} bytes)", shown, info.st_size));
  }
  // A file that grows while it is read is still cut at the limit.
  std::string text;
  text.reserve(static_cast<std::size_t>(info.st_size));
  char chunk[1 << 16];
  while (true) {
    const ssize_t got = ::read(file.get(), chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw core::InputError(argument, "a readable file",
                             fmt::format("{} ({})", shown, std::system_category().message(errno)));
    }
    if (got == 0) break;
    text.append(chunk, static_cast<std::size_t>(got));
    if (text.size() > max_bytes) {
      throw core::InputError(argument, fmt::format("a file of at most {} bytes", max_bytes),
                             fmt::format("{} (grew while read)", shown));
    }
  }
  return text;
}

}  // namespace vssga::app
