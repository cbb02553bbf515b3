// A graceful stop of every long command (docs/RELIABILITY.md section 10): on SIGINT, SIGTERM
// or SIGHUP, tune, sweep, verify, report and simulate stop within about one simulation per
// thread, say so on stderr, exit 130 and leave no temporary file; tune and sweep keep their
// checkpoints (the resume tests of test_cli_faults.cpp send all three signals).
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_driver.hpp"
#include "tiny_sweep.hpp"

namespace {

using namespace vssga;
namespace fs = std::filesystem;
using std::chrono::milliseconds;

/// Waits until `predicate` holds or the process ends; false on timeout.
template <class Predicate>
bool wait_until(Predicate predicate, test::Process& process,
                milliseconds timeout = milliseconds(120'000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (predicate()) return true;
    if (!process.running()) return predicate();
    std::this_thread::sleep_for(milliseconds(2));
  }
  return false;
}

/// Every entry under `dir` whose name marks a temporary file or directory of vssga.
std::vector<std::string> temporaries_under(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find("vssga-tmp") != std::string::npos) found.push_back(entry.path().string());
  }
  return found;
}

/// A stand-in gnuplot (a shell script) first on PATH.
test::RunOptions with_fake_gnuplot(const test::TempTree& dir, const std::string& name,
                                   const std::string& body) {
  const fs::path bin = dir.path() / name;
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\n" << body;
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const char* path = std::getenv("PATH");
  test::RunOptions options;
  options.environment = {fmt::format("PATH={}:{}", bin.string(), path != nullptr ? path : "")};
  return options;
}

}  // namespace

TEST_CASE("stop: verify stops on SIGINT, SIGTERM and SIGHUP with 130 and leaves no scratch run") {
  test::TempTree dir("stop-verify");
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << signal);
    const fs::path tmpdir = dir.path() / fmt::format("tmp-{}", signal);
    fs::create_directories(tmpdir);
    test::RunOptions options;
    options.environment = {"TMPDIR=" + tmpdir.string()};
    test::Process verify({"verify", "--threads", "2"}, options);
    // Stopped while its first golden run is under way: its scratch checkpoint exists.
    REQUIRE(wait_until(
        [&] {
          for (const auto& entry : fs::directory_iterator(tmpdir)) {
            if (fs::exists(entry.path() / "case1" / "checkpoint.vck")) return true;
          }
          return false;
        },
        verify));
    verify.send(signal);
    const test::RunResult r = verify.wait();
    CHECK_MESSAGE(r.status == 130, r.describe() << ": " << r.err);
    CHECK(r.err.find("vssga verify: stopped by a signal; golden small") != std::string::npos);
    CHECK(r.err.find("second interrupt") == std::string::npos);
    CHECK(fs::is_empty(tmpdir));
  }
}

TEST_CASE("stop: a generation in progress is given up within about one simulation per thread") {
  test::TempTree dir("stop-generation");
  const fs::path config = dir.write("c.toml", test::slow_tune_config(12, 5));
  const fs::path out = dir.path() / "run";
  // One simulation per chunk (--lanes 1): a chunk of SIMD lanes is the unit a thread finishes.
  test::Process tune({"tune", "--config", config.string(), "--out", out.string(), "--threads", "2",
                      "--lanes", "1"});
  // Generation 0 is evaluated and checkpointed; generation 1 (10 children, 5 simulations a
  // thread) has begun.
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(wait_until([&] { return fs::exists(out / "case1" / "checkpoint.vck"); }, tune));
  const double generation0_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::this_thread::sleep_for(milliseconds(100));
  const auto signalled = std::chrono::steady_clock::now();
  tune.send(SIGTERM);
  const test::RunResult r = tune.wait();
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  INFO(r.err);
  CHECK(r.status == 130);
  // Before, the generation ran to its end ("after generation 1").
  CHECK(r.err.find("stopped after generation 0 of case 1; resume with") != std::string::npos);
  CHECK(stop_s < generation0_s);
  CHECK(temporaries_under(out).empty());
  CHECK(test::incomplete_files(out).empty());
  // The run continues from generation 0's checkpoint to the end.
  const test::RunResult resumed =
      test::run_vssga({"tune", "--resume", out.string(), "--quiet", "--threads", "2"});
  CHECK_MESSAGE(resumed.status == 0, resumed.err);
  CHECK(fs::exists(out / "case1" / "best.json"));
}

TEST_CASE("stop: tune --quiet still says that it stopped, and how to resume") {
  test::TempTree dir("stop-quiet");
  const fs::path config = dir.write("c.toml", test::slow_tune_config(6, 5));
  const fs::path out = dir.path() / "run";
  test::Process tune({"tune", "--config", config.string(), "--out", out.string(), "--quiet",
                      "--threads", "2", "--lanes", "1"});
  REQUIRE(wait_until([&] { return fs::exists(out / "case1" / "checkpoint.vck"); }, tune));
  tune.send(SIGHUP);
  const test::RunResult r = tune.wait();
  CHECK(r.status == 130);
  CHECK(r.err ==
        fmt::format("vssga tune: stopped; resume with: vssga tune --resume {}\n", out.string()));
}

TEST_CASE("stop: simulate stops after its one simulation, with 130, having written nothing") {
  test::TempTree dir("stop-simulate");
  const fs::path out = dir.path() / "sim";
  // 4 * 10^5 steps: a few seconds.
  test::Process simulate({"simulate", "--case", "1", "--servo-period", "1e-4", "--substeps", "8",
                          "--out", out.string()});
  REQUIRE(wait_until([&] { return fs::exists(out); }, simulate));
  std::this_thread::sleep_for(milliseconds(100));
  simulate.send(SIGINT);
  const test::RunResult r = simulate.wait();
  CHECK_MESSAGE(r.status == 130, r.describe() << ": " << r.err);
  CHECK(r.err ==
        "vssga simulate: stopped by a signal; after the simulation, before writing anything\n");
  CHECK(r.out.empty());
  CHECK(fs::is_empty(out));
}

TEST_CASE("stop: report stops while plotting with 130, report.md as it was, no temporary image") {
  test::TempTree dir("stop-report");
  const fs::path spec = dir.write("sweep.toml", test::tiny_sweep_toml(2));
  const fs::path sweep = dir.path() / "sweep";
  // The runs' plots fail at once (a gnuplot that exits 1): warnings, no images.
  const test::RunResult made =
      test::run_vssga({"sweep", "--config", spec.string(), "--out", sweep.string(), "--quiet"},
                      with_fake_gnuplot(dir, "failing", "exit 1\n"));
  REQUIRE_MESSAGE(made.status == 0, made.err);
  const fs::path started = dir.path() / "started";
  test::Process report(
      {"report", sweep.string(), "--quiet"},
      with_fake_gnuplot(dir, "hang",
                        fmt::format("touch '{}'\nexec sleep 1000\n", started.string())));
  REQUIRE(wait_until([&] { return fs::exists(started); }, report));
  report.send(SIGTERM);
  const test::RunResult r = report.wait();
  CHECK_MESSAGE(r.status == 130, r.describe() << ": " << r.err);
  CHECK(r.seconds < 30);
  CHECK(r.err.find("vssga report: stopped by a signal; report.md is as it was; run the same "
                   "command again\n") != std::string::npos);
  CHECK_FALSE(fs::exists(sweep / "report.md"));
  CHECK(temporaries_under(sweep).empty());
}
