#include "vssga/app/io/file_descriptor.hpp"

#include <unistd.h>

namespace vssga::app {

FileDescriptor::~FileDescriptor() {
  if (fd_ >= 0) ::close(fd_);
}

int FileDescriptor::close() noexcept {
  const int fd = fd_;
  fd_ = -1;
  return fd >= 0 ? ::close(fd) : 0;
}

}  // namespace vssga::app
