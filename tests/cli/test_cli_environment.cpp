// The environment vssga runs in (docs/RELIABILITY.md section 10): a TMPDIR that is missing,
// not a directory or not writable is named like bad input (exit 2, one line), wherever it is
// read; HOME and the locale are not read at all, so a bad one changes nothing.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_driver.hpp"

namespace fs = std::filesystem;
using vssga::test::RunOptions;
using vssga::test::RunResult;
using vssga::test::TempTree;

namespace {

RunOptions with_environment(std::vector<std::string> environment) {
  RunOptions options;
  options.environment = std::move(environment);
  options.timeout = std::chrono::milliseconds(60'000);
  return options;
}

}  // namespace

TEST_CASE("environment: a TMPDIR that is missing or not a directory is named, exit 2") {
  TempTree dir("environment-tmpdir");
  const fs::path file = dir.write("file", "x");
  for (const auto& [tmpdir, reason] :
       {std::pair<std::string, std::string>{"/nonexistent", "No such file or directory"},
        {file.string(), "not a directory"},
        {(file / "below").string(), "Not a directory"}}) {
    CAPTURE(tmpdir);
    const RunResult r = vssga::test::run_vssga({"verify"}, with_environment({"TMPDIR=" + tmpdir}));
    CHECK(r.status == 2);
    CHECK(r.err == fmt::format("vssga: error: TMPDIR: expected a writable directory for temporary "
                               "files (or TMPDIR unset: /tmp), found \"{}\" ({})\n",
                               tmpdir, reason));
    CHECK(r.out.empty());
  }
  // A directory that refuses new directories (procfs): named as well, by the one it refused.
  const RunResult proc = vssga::test::run_vssga({"verify"}, with_environment({"TMPDIR=/proc"}));
  CHECK(proc.status == 2);
  CHECK(proc.err.starts_with("vssga: error: TMPDIR: expected a writable directory"));
  CHECK(std::count(proc.err.begin(), proc.err.end(), '\n') == 1);
}

TEST_CASE("environment: a bad locale and a missing HOME change nothing") {
  const std::vector<std::vector<std::string>> commands = {
      {"tune", "--print-config"},
      {"simulate", "--case", "1", "--kp", "12000.5", "--json"},
      {"dynamics", "--pose", "qn"}};
  for (const std::vector<std::string>& args : commands) {
    CAPTURE(args[0]);
    const RunResult plain = vssga::test::run_vssga(args);
    REQUIRE_MESSAGE(plain.status == 0, plain.err);
    for (const std::vector<std::string>& environment :
         {std::vector<std::string>{"LC_ALL=xx_XX.bogus", "LANG=bogus"},
          std::vector<std::string>{"LC_ALL=de_DE.UTF-8", "LC_NUMERIC=de_DE.UTF-8"},
          std::vector<std::string>{"HOME=/nonexistent"}}) {
      CAPTURE(environment.front());
      const RunResult r = vssga::test::run_vssga(args, with_environment(environment));
      CHECK(r.status == 0);
      CHECK(r.out == plain.out);
      CHECK(r.err == plain.err);
    }
  }
}
