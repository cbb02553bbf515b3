// The names vssga gives what it writes (docs/RELIABILITY.md section 10): a default output
// directory is unique however many runs start at once, and a temporary file carries vssga's
// own marker, so that only its own leftovers are ever removed.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "cli_driver.hpp"

namespace fs = std::filesystem;
using vssga::test::RunResult;
using vssga::test::TempTree;

TEST_CASE("outputs: tune runs started at once without --out each get their own directory") {
  TempTree dir("outputs-default-names");
  const fs::path config = dir.write("c.toml", vssga::test::tiny_tune_config(8, 1));
  vssga::test::RunOptions here;
  here.working_directory = dir.path();
  // Six at once: before, every run after the first of a second exited 2 ("already exists").
  std::vector<std::unique_ptr<vssga::test::Process>> runs;
  for (int i = 0; i < 6; ++i) {
    runs.push_back(std::make_unique<vssga::test::Process>(
        std::vector<std::string>{"tune", "--config", config.string(), "--quiet", "--threads", "1"},
        here));
  }
  for (auto& run : runs) {
    const RunResult r = run->wait();
    CHECK_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  }
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir.path() / "runs")) {
    names.insert(entry.path().filename().string());
    CHECK(fs::exists(entry.path() / "case1" / "best.json"));
  }
  CHECK(names.size() == 6);
  // The names are runs/<date>-<time>, then -2, -3, ... for the later ones of one second.
  for (const std::string& name : names) {
    CAPTURE(name);
    CHECK(name.size() >= 15);
    CHECK(name[8] == '-');
  }
}
