#include "vssga/app/io/environment.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string>
#include <system_error>

#include "vssga/app/io/path_text.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {

std::filesystem::path temporary_directory() {
  // std::filesystem::temp_directory_path() reads the same variables but reports a bad one as
  // a filesystem_error ("temp_directory_path: Not a directory"): a bug's exit status 1 and no
  // name of the variable to fix.
  const char* value = std::getenv("TMPDIR");
  const bool set = value != nullptr && *value != '\0';
  const std::string path = set ? value : "/tmp";
  const auto refuse = [&](const std::string& reason) {
    throw core::InputError(
        "TMPDIR", "a writable directory for temporary files (or TMPDIR unset: /tmp)",
        fmt::format("{}{} ({})", set ? "" : "unset, and ", quoted_path(path), reason));
  };
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) refuse(std::system_category().message(errno));
  if (!S_ISDIR(info.st_mode)) refuse("not a directory");
  if (::access(path.c_str(), W_OK | X_OK) != 0) refuse(std::system_category().message(errno));
  return path;
}

}  // namespace vssga::app
