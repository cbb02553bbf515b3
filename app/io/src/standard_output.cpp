#include "vssga/app/io/standard_output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iostream>
#include <system_error>

#include "vssga/core/error.hpp"

namespace vssga::app {

void finish_standard_output() {
  std::cout.flush();
  const bool stream_failed = !std::cout || std::ferror(stdout) != 0;
  // errno of the write that failed is long gone (isatty and friends set it since): ask the
  // descriptor again with one byte, which only a broken output ever sees.
  int earlier_errno = 0;
  if (stream_failed) {
    errno = 0;
    if (::write(STDOUT_FILENO, "\n", 1) < 0) earlier_errno = errno;
  }
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  const int flush_errno = errno;
  // close() reports what a file system defers until then (NFS quotas, for one). stdout is not
  // used again: what follows writes to stderr only.
  errno = 0;
  const bool close_failed = ::close(STDOUT_FILENO) != 0 && errno != EBADF;
  const int close_errno = errno;
  if (stream_failed || flush_failed || close_failed) {
    const int error = flush_errno != 0   ? flush_errno
                      : close_errno != 0 ? close_errno
                                         : earlier_errno;
    throw core::InputError(
        "standard output", "a writable output",
        error != 0 ? std::system_category().message(error) : std::string("a failed write"));
  }
}

}  // namespace vssga::app
