#include <doctest/doctest.h>
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace fs = std::filesystem;
using vssga::core::InputError;
using vssga::core::write_file_atomically;

namespace {

/// A fresh, empty directory removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() / fmt::format("vssga-atomic-{}-{}", ::getpid(), counter++);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST_CASE("write_file_atomically writes the content and leaves no temporary file") {
  const TempDir dir;
  const fs::path target = dir.path() / "result.json";
  const std::string content = std::string("{\"a\": 1}\n") + std::string(100'000, 'x');
  write_file_atomically(target, content);
  CHECK(read_all(target) == content);
  CHECK(entries(dir.path()) == 1);
}

TEST_CASE("write_file_atomically replaces an existing file, empty content included") {
  const TempDir dir;
  const fs::path target = dir.path() / "out.txt";
  write_file_atomically(target, "old content that is longer");
  write_file_atomically(target, "new");
  CHECK(read_all(target) == "new");
  write_file_atomically(target, "");
  CHECK(fs::file_size(target) == 0);
  CHECK(entries(dir.path()) == 1);
}

TEST_CASE("write_file_atomically names the path and the system error for a missing directory") {
  const TempDir dir;
  const fs::path target = dir.path() / "missing" / "out.txt";
  const std::string expected =
      fmt::format("cannot write '{}': creating '{}.tmp-{}' failed: No such file or directory",
                  target.string(), target.string(), ::getpid());
  CHECK_THROWS_WITH_AS(write_file_atomically(target, "x"), expected.c_str(), InputError);
}

TEST_CASE("write_file_atomically fails cleanly when the parent is not a directory") {
  // Permission bits do not stop root, so use a parent that is a regular file (ENOTDIR).
  const TempDir dir;
  const fs::path blocker = dir.path() / "plain-file";
  write_file_atomically(blocker, "I am a file");
  CHECK_THROWS_WITH_AS(write_file_atomically(blocker / "out.txt", "x"),
                       doctest::Contains("Not a directory"), InputError);
  CHECK(entries(dir.path()) == 1);
}

TEST_CASE("write_file_atomically leaves the target and no temporary file when rename fails") {
  const TempDir dir;
  const fs::path target = dir.path() / "occupied";
  fs::create_directories(target / "child");  // rename(file, non-empty directory) fails
  const std::string expected = fmt::format("cannot write '{}': rename failed", target.string());
  CHECK_THROWS_WITH_AS(write_file_atomically(target, "x"), doctest::Contains(expected.c_str()),
                       InputError);
  CHECK(fs::is_directory(target / "child"));
  CHECK(entries(dir.path()) == 1);
}
