// Running sweeps: shards merged give the unsharded results byte for byte, a stopped sweep
// resumes (finished runs skipped, the interrupted one continued from its checkpoint) to the
// same results, and a sweep directory refuses what it must (foreign directory, changed
// configuration, a second writer).
#include <doctest/doctest.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "app_test_support.hpp"
#include "tiny_sweep.hpp"
#include "vssga/app/report/sweep_report.hpp"
#include "vssga/app/sweep/sweep_runner.hpp"
#include "vssga/app/sweep/sweep_spec.hpp"
#include "vssga/core/error.hpp"

namespace {

using namespace vssga;
namespace fs = std::filesystem;

/// 4 tune runs of 3 generations (tiny_sweep.hpp).
const std::string kTinySweep = test::tiny_sweep_toml(3);

/// Plots are not what these tests check and gnuplot costs ~1 s per run: while alive, a
/// stand-in `gnuplot` that renders nothing comes first on PATH, and warnings are silenced.
class WithoutPlots {
 public:
  explicit WithoutPlots(const fs::path& dir)
      : old_path_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    fs::create_directories(dir);
    const fs::path fake = dir / "gnuplot";
    std::ofstream(fake) << "#!/bin/sh\n/bin/cat > /dev/null\nexit 1\n";
    fs::permissions(fake, fs::perms::owner_all);
    ::setenv("PATH", (dir.string() + ":" + old_path_).c_str(), 1);
    old_level_ = spdlog::get_level();
    spdlog::set_level(spdlog::level::err);
  }
  ~WithoutPlots() {
    ::setenv("PATH", old_path_.c_str(), 1);
    spdlog::set_level(old_level_);
  }
  WithoutPlots(const WithoutPlots&) = delete;
  WithoutPlots& operator=(const WithoutPlots&) = delete;

 private:
  std::string old_path_;
  spdlog::level::level_enum old_level_;
};

app::SweepOutcome sweep(const app::SweepPlan& plan, const fs::path& dir, std::size_t jobs,
                        std::size_t threads, app::Shard shard = {},
                        std::optional<std::pair<std::size_t, int>> stop = {}, bool force = false) {
  app::SweepOptions options;
  options.jobs = jobs;
  options.threads = threads;
  options.shard = shard;
  options.quiet = true;
  options.force = force;
  options.stop_run_after_generation = stop;
  return app::run_sweep(plan, kTinySweep, dir, options);
}

std::size_t rows_of(const fs::path& csv) {
  std::size_t lines = 0;
  for (char c : test::file_text(csv)) lines += c == '\n';
  return lines - 1;
}

}  // namespace

TEST_CASE(
    "sweep shards: 0/3, 1/3 and 2/3 merged give the unsharded sweep's results byte for byte") {
  test::ScratchDir scratch("sweep-shards");
  const WithoutPlots no_plots(scratch.path() / "bin");
  const app::SweepPlan plan = app::parse_sweep(kTinySweep, "tiny.toml");
  REQUIRE(plan.runs.size() == 4);

  const fs::path whole = scratch.path() / "whole";
  const app::SweepOutcome all = sweep(plan, whole, 2, 1);
  CHECK(all.status == 0);
  CHECK(all.finished == 4);
  const std::string expected = test::file_text(whole / "results_deterministic.csv");
  CHECK(expected.rfind(app::results_header(plan, false) + "\n0,0000-case1-seed1-vss_on,1,1,true,",
                       0) == 0);
  CHECK(rows_of(whole / "results_deterministic.csv") == 4);
  CHECK(test::file_text(whole / "results.csv").rfind(app::results_header(plan, true) + "\n", 0) ==
        0);
  CHECK(app::results_header(plan, true).ends_with(",diverged_evaluations,wall_time_s"));
  CHECK(fs::exists(whole / "runs" / "0003-case2-seed1-vss_off" / "case2" / "history.csv"));
  CHECK(test::file_text(whole / "plan.csv") == plan.plan_csv());

  std::vector<fs::path> shards;
  for (std::size_t i = 0; i < 3; ++i) {
    shards.push_back(scratch.path() / ("shard" + std::to_string(i)));
    const app::SweepOutcome part = sweep(plan, shards.back(), 1, 2, app::Shard{i, 3});
    CHECK(part.status == 0);
    CHECK(part.selected == (i == 0 ? 2u : 1u));  // indices 0,3 | 1 | 2
    for (const auto& [index, row] : app::read_results_file(shards.back() / "results.csv")) {
      CHECK(index % 3 == i);
    }
  }
  const fs::path merged = scratch.path() / "merged";
  CHECK(app::merge_sweeps(merged, shards, true) == 0);
  CHECK(test::file_text(merged / "results_deterministic.csv") == expected);
  CHECK(fs::exists(merged / "runs" / "0003-case2-seed1-vss_off" / "case2" / "best.json"));
  // The merged directory is a sweep directory like any other: the report reads it.
  const fs::path report = app::write_sweep_report(merged);
  CHECK(test::file_text(report).find("| case 2 | 1 / 1 |") != std::string::npos);

  // Two of three shards: a partial merge, the missing runs counted.
  CHECK(app::merge_sweeps(scratch.path() / "partial", {shards[0], shards[1]}, true) == 1);
  // A directory of another sweep is refused.
  const fs::path other = scratch.path() / "other";
  fs::create_directories(other);
  std::ofstream(other / "plan.csv") << "run_index,run_id,config_hash\n";
  CHECK_THROWS_AS(app::merge_sweeps(scratch.path() / "bad", {shards[0], other}, true),
                  core::InputError);
}

TEST_CASE(
    "sweep resume: a stopped sweep skips its finished runs and continues the interrupted one") {
  test::ScratchDir scratch("sweep-resume");
  const WithoutPlots no_plots(scratch.path() / "bin");
  const app::SweepPlan plan = app::parse_sweep(kTinySweep, "tiny.toml");
  const fs::path whole = scratch.path() / "whole";
  REQUIRE(sweep(plan, whole, 1, 1).status == 0);

  const fs::path dir = scratch.path() / "stopped";
  const app::SweepOutcome first = sweep(plan, dir, 1, 1, {}, std::pair<std::size_t, int>{2, 1});
  CHECK(first.status == 130);
  CHECK(first.finished == 2);
  CHECK(rows_of(dir / "results.csv") == 2);
  CHECK(fs::exists(dir / "runs" / "0002-case2-seed1-vss_on" / "case2" / "checkpoint.vck"));
  CHECK_FALSE(fs::exists(dir / "runs" / "0003-case2-seed1-vss_off"));
  const fs::path finished_best = dir / "runs" / "0000-case1-seed1-vss_on" / "case1" / "best.json";
  const auto stamp = fs::last_write_time(finished_best);

  const app::SweepOutcome second = sweep(plan, dir, 2, 1);
  CHECK(second.status == 0);
  CHECK(second.skipped == 2);
  CHECK(second.resumed == 1);
  CHECK(second.started == 2);
  CHECK(fs::last_write_time(finished_best) == stamp);
  CHECK(test::file_text(dir / "results_deterministic.csv") ==
        test::file_text(whole / "results_deterministic.csv"));

  // Everything finished: a third run does nothing and changes nothing.
  const app::SweepOutcome third = sweep(plan, dir, 2, 1);
  CHECK(third.skipped == 4);
  CHECK(third.started == 0);
  CHECK(test::file_text(dir / "results_deterministic.csv") ==
        test::file_text(whole / "results_deterministic.csv"));
}

TEST_CASE(
    "sweep directory: a foreign directory, a changed configuration and a second writer are "
    "refused") {
  test::ScratchDir scratch("sweep-dir");
  const WithoutPlots no_plots(scratch.path() / "bin");
  const app::SweepPlan plan = app::parse_sweep(kTinySweep, "tiny.toml");

  const fs::path foreign = scratch.path() / "foreign";
  fs::create_directories(foreign);
  std::ofstream(foreign / "notes.txt") << "mine\n";
  CHECK_THROWS_WITH(
      sweep(plan, foreign, 1, 1),
      doctest::Contains(
          "--out: expected a new or empty directory, or a sweep directory to resume"));

  const fs::path dir = scratch.path() / "sweep";
  {
    const app::SweepDirectory open(plan, kTinySweep, dir, "--out", false);
    CHECK_THROWS_WITH(sweep(plan, dir, 1, 1), doctest::Contains("is locked by a running vssga"));
  }
  REQUIRE(sweep(plan, dir, 2, 1, app::Shard{0, 2}).status == 0);  // runs 0 and 2

  // The same ids with another configuration (5 generations): refused, or discarded with force.
  const app::SweepPlan plan5 = app::parse_sweep(test::tiny_sweep_toml(5), "tiny.toml");
  CHECK(plan5.runs[0].id == plan.runs[0].id);
  CHECK_THROWS_WITH(sweep(plan5, dir, 1, 1),
                    doctest::Contains("holds a run of another configuration"));
  const app::SweepOutcome forced = sweep(plan5, dir, 2, 1, app::Shard{0, 2}, {}, true);
  CHECK(forced.status == 0);
  CHECK(forced.started == 2);
  for (const auto& [index, row] : app::read_results_file(dir / "results.csv")) {
    // generations,evaluations,cache_hits,diverged_evaluations end the deterministic part.
    std::string rest = row.deterministic;
    for (int k = 0; k < 3; ++k) rest.erase(rest.rfind(','));
    CHECK(rest.substr(rest.rfind(',') + 1) == "5");
  }
}
