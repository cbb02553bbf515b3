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
  const std::string expected = fmt::format(
      "cannot write '{}': creating '{}' failed: No such file or directory", target.string(),
      (target.parent_path() / fmt::format(".out.txt.vssga-tmp-{}", ::getpid())).string());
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

TEST_CASE("write_file_atomically: the temporary file is hidden and recognised as one") {
  using vssga::core::is_temporary_file_name;
  CHECK(is_temporary_file_name(".checkpoint.vck.vssga-tmp-12345"));
  CHECK(is_temporary_file_name(".best.png.vssga-tmp-1"));
  CHECK(vssga::core::temporary_name_for("best.json") ==
        fmt::format(".best.json.vssga-tmp-{}", ::getpid()));
  CHECK(is_temporary_file_name(vssga::core::temporary_name_for("x")));
  CHECK_FALSE(is_temporary_file_name("checkpoint.vck.vssga-tmp-12345"));  // not hidden
  CHECK_FALSE(is_temporary_file_name(".vssga.lock"));
  CHECK_FALSE(is_temporary_file_name(".x.vssga-tmp-"));  // no pid
  CHECK_FALSE(is_temporary_file_name(".x.vssga-tmp-12a"));
  CHECK_FALSE(is_temporary_file_name(".vssga-tmp-12"));  // no name
  CHECK_FALSE(is_temporary_file_name("history.csv"));
  // Another program's temporary files, in the pattern vssga itself used before: not ours.
  CHECK_FALSE(is_temporary_file_name(".checkpoint.vck.tmp-12345"));
  CHECK_FALSE(is_temporary_file_name(".swap.tmp-1"));
}

TEST_CASE("remove_temporary_files removes leftovers of a killed writer and nothing else") {
  const TempDir dir;
  write_file_atomically(dir.path() / "result.json", "{}");
  std::ofstream(dir.path() / ".result.json.vssga-tmp-999999") << "half a fi";
  std::ofstream(dir.path() / ".plot.png.vssga-tmp-42") << "\x89PN";
  std::ofstream(dir.path() / ".vssga.lock");
  std::ofstream(dir.path() / ".editor.txt.tmp-42") << "another program's";
  fs::create_directories(dir.path() / ".sub.vssga-tmp-7");  // a directory of that name stays
  CHECK(vssga::core::remove_temporary_files(dir.path()) == 2);
  CHECK(fs::exists(dir.path() / "result.json"));
  CHECK(fs::exists(dir.path() / ".vssga.lock"));
  CHECK(fs::exists(dir.path() / ".editor.txt.tmp-42"));
  CHECK(fs::exists(dir.path() / ".sub.vssga-tmp-7"));
  CHECK(entries(dir.path()) == 4);
  CHECK(vssga::core::remove_temporary_files(dir.path() / "missing") == 0);  // no throw
}
