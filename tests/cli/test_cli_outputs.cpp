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

TEST_CASE("outputs: leftovers are removed by vssga's own temporary names only, never others'") {
  TempTree dir("outputs-temporary-names");
  const fs::path config = dir.write("c.toml", vssga::test::tiny_tune_config(8, 1));
  const fs::path run = dir.path() / "run";
  // Another program's files in the pattern vssga used to remove (".*.tmp-<digits>"), and
  // leftovers of a killed vssga, in the run directory and a case directory.
  const std::vector<fs::path> others = {dir.write("run/.notes.txt.tmp-123", "mine"),
                                        dir.write("run/case1/.plot.tmp-9", "mine too")};
  const std::vector<fs::path> ours = {dir.write("run/.config.toml.vssga-tmp-99999", "[run]\n"),
                                      dir.write("run/case1/.history.csv.vssga-tmp-5", "gen")};
  const RunResult r = vssga::test::run_vssga(
      {"tune", "--config", config.string(), "--out", run.string(), "--force", "--quiet"});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  for (const fs::path& path : others) CHECK(fs::exists(path));
  for (const fs::path& path : ours) CHECK_FALSE(fs::exists(path));
  // A sweep directory, resumed: the same at its top and in runs/.
  const fs::path spec = dir.write("s.toml",
                                  "[base.ga]\npopulation = 8\ngenerations = 1\nelites = 2\n"
                                  "[base.trajectory]\ntotal_time_s = 0.5\nramp_time_s = 0.125\n"
                                  "[axes]\ncase = [1]\n");
  const fs::path sweep = dir.path() / "sweep";
  const std::vector<std::string> sweep_args = {"sweep", "--config",     spec.string(),
                                               "--out", sweep.string(), "--quiet"};
  REQUIRE(vssga::test::run_vssga(sweep_args).status == 0);
  const fs::path other = dir.write("sweep/.results.csv.tmp-77", "someone's");
  const fs::path other_dir = sweep / "runs" / ".0000-case1.tmp-77";
  fs::create_directories(other_dir);
  const fs::path our = dir.write("sweep/.results.csv.vssga-tmp-77", "ours");
  const fs::path our_dir = sweep / "runs" / ".0000-case1.vssga-tmp-77";
  fs::create_directories(our_dir);
  const RunResult again = vssga::test::run_vssga(sweep_args);
  REQUIRE_MESSAGE(again.status == 0, again.err);
  CHECK(fs::exists(other));
  CHECK(fs::exists(other_dir));
  CHECK_FALSE(fs::exists(our));
  CHECK_FALSE(fs::exists(our_dir));  // a killed merge's copy of a run
}
