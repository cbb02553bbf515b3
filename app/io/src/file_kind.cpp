#include "vssga/app/io/file_kind.hpp"

#include <sys/stat.h>

namespace vssga::app {

const char* kind_of(std::filesystem::file_type type) noexcept {
  using std::filesystem::file_type;
  switch (type) {
    case file_type::regular:
      return "a file";
    case file_type::directory:
      return "a directory";
    case file_type::symlink:
      return "a symbolic link";
    case file_type::fifo:
      return "a FIFO";
    case file_type::socket:
      return "a socket";
    case file_type::block:
      return "a block device";
    case file_type::character:
      return "a character device";
    case file_type::not_found:
      return "missing";
    default:
      return "not a regular file";
  }
}

const char* kind_of_mode(mode_t mode) noexcept {
  using std::filesystem::file_type;
  const file_type type = S_ISREG(mode)    ? file_type::regular
                         : S_ISDIR(mode)  ? file_type::directory
                         : S_ISLNK(mode)  ? file_type::symlink
                         : S_ISFIFO(mode) ? file_type::fifo
                         : S_ISSOCK(mode) ? file_type::socket
                         : S_ISBLK(mode)  ? file_type::block
                         : S_ISCHR(mode)  ? file_type::character
                                          : file_type::unknown;
  return kind_of(type);
}

}  // namespace vssga::app
