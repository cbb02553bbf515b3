#pragma once
/// An open POSIX file descriptor that is closed on every path out, an exception's included, so
/// that code reading or copying through open(2) and read(2) closes nothing by hand.

namespace vssga::app {

class FileDescriptor {
 public:
  /// Takes ownership of `fd` (a negative value: none, as a failed open(2) returns).
  explicit FileDescriptor(int fd) noexcept : fd_(fd) {}
  /// Closes the descriptor if still open; close's result is lost here (use close() where a
  /// written file's last error matters).
  ~FileDescriptor();
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  /// Moves ownership (a function may open and hand the descriptor back); `other` holds none.
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FileDescriptor& operator=(FileDescriptor&&) = delete;

  [[nodiscard]] int get() const noexcept { return fd_; }
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }

  /// Closes now and returns close(2)'s result: 0, or -1 with errno set (a write's error may
  /// show only here). Afterwards the object holds none.
  int close() noexcept;

 private:
  int fd_;
};

}  // namespace vssga::app
