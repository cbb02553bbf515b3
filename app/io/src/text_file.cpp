#include "vssga/app/io/text_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <string_view>
#include <system_error>
#include <utility>

#include "vssga/app/io/file_descriptor.hpp"
#include "vssga/app/io/file_kind.hpp"
#include "vssga/app/io/path_text.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {

void require_non_empty_path(const std::string& path, const std::string& argument) {
  if (path.empty()) throw core::InputError(argument, "a path", "an empty string");
}

namespace {

/// Opens `path` for reading and checks, on the descriptor, that it is a regular file of at most
/// `max_bytes`; returns the descriptor and the file's size.
std::pair<FileDescriptor, std::size_t> open_checked(const std::string& path,
                                                    const std::string& argument,
                                                    std::size_t max_bytes) {
  require_non_empty_path(path, argument);
  const std::string shown = quoted_path(path);
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; the kind is checked on
  // the open descriptor, so nothing can be swapped in between the check and the read.
  FileDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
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
  const auto size = static_cast<std::size_t>(info.st_size);
  return {std::move(file), size};
}

/// Reads the whole of `fd` in pieces, handing each to `take`; a file that grows while it is
/// read is still cut at the limit.
template <class Take>
void read_pieces(int fd, const std::string& path, const std::string& argument,
                 std::size_t max_bytes, Take&& take) {
  std::size_t total = 0;
  char chunk[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw core::InputError(
          argument, "a readable file",
          fmt::format("{} ({})", quoted_path(path), std::system_category().message(errno)));
    }
    if (got == 0) break;
    total += static_cast<std::size_t>(got);
    if (total > max_bytes) {
      throw core::InputError(argument, fmt::format("a file of at most {} bytes", max_bytes),
                             fmt::format("{} (grew while read)", quoted_path(path)));
    }
    take(std::string_view(chunk, static_cast<std::size_t>(got)));
  }
}

}  // namespace

std::string read_text_file(const std::string& path, const std::string& argument,
                           std::size_t max_bytes) {
  const auto [file, size] = open_checked(path, argument, max_bytes);
  std::string text;
  text.reserve(size);
  read_pieces(file.get(), path, argument, max_bytes,
              [&text](std::string_view piece) { text.append(piece); });
  return text;
}

void for_each_line(const std::string& path, const std::string& argument, std::size_t max_bytes,
                   std::size_t max_line_bytes,
                   const std::function<void(std::string_view line, std::size_t number)>& on_line) {
  const auto [file, size] = open_checked(path, argument, max_bytes);
  (void)size;
  std::string line;  // the line being assembled: never more than max_line_bytes
  std::size_t number = 0;
  const auto finish = [&] {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) on_line(line, number);
    line.clear();
  };
  read_pieces(file.get(), path, argument, max_bytes, [&](std::string_view piece) {
    while (!piece.empty()) {
      const std::size_t end = piece.find('\n');
      const std::string_view part = piece.substr(0, end);
      if (line.size() + part.size() > max_line_bytes + 1) {  // + 1: a "\r" before the "\n"
        throw core::InputError(fmt::format("{}:{}", path, number + 1),
                               fmt::format("a line of at most {} bytes", max_line_bytes),
                               "a longer line");
      }
      line.append(part);
      if (end == std::string_view::npos) break;
      finish();
      piece.remove_prefix(end + 1);
    }
  });
  if (!line.empty()) finish();
}

}  // namespace vssga::app
