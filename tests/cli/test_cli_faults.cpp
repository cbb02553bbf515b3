// Faults a long run must survive: kill -9 at any moment, SIGINT/SIGTERM, a full disk, an
// unwritable directory, a second process on the same directory, tampered checkpoints, a
// missing gnuplot. After each: no half-written file, and a resume gives the results of an
// uninterrupted run, byte for byte.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "cli_driver.hpp"
#include "tiny_sweep.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/rng_streams.hpp"

namespace {

using namespace vssga;
namespace fs = std::filesystem;
using std::chrono::milliseconds;

/// The last line of `text` (without its line end; "" for none).
std::string last_line(const std::string& text) {
  std::string body = text;
  while (!body.empty() && body.back() == '\n') body.pop_back();
  const std::size_t start = body.rfind('\n');
  return start == std::string::npos ? body : body.substr(start + 1);
}

/// Files that must be equal between runs: all but timing.csv (wall time), pictures and the lock.
bool deterministic(const std::string& relative) {
  return relative.find("timing.csv") == std::string::npos &&
         relative.find(".png") == std::string::npos && relative.find(".svg") == std::string::npos &&
         relative.find(".vssga.lock") == std::string::npos;
}

/// The same files pass `keep` in both directories, with the same bytes; returns how many were
/// compared (at least 7: a whole tune run's result files).
int check_same_results(const fs::path& expected, const fs::path& actual,
                       bool (*keep)(const std::string&) = deterministic) {
  int compared = 0;
  std::vector<std::string> expected_files, actual_files;
  for (const std::string& f : test::files_in(expected)) {
    if (keep(f)) expected_files.push_back(f);
  }
  for (const std::string& f : test::files_in(actual)) {
    if (keep(f)) actual_files.push_back(f);
  }
  CHECK(expected_files == actual_files);
  for (const std::string& f : expected_files) {
    INFO("file " << f);
    CHECK(test::read_file(expected / f) == test::read_file(actual / f));
    ++compared;
  }
  CHECK(compared >= 7);
  return compared;
}

// A checkpoint after every generation (--checkpoint-interval 0): these runs take well under the
// default 2 s, so with it a kill would only ever find the first or the last checkpoint.
std::vector<std::string> tune_args(const fs::path& config, const fs::path& out) {
  return {"tune",      "--config", config.string(),         "--out", out.string(), "--quiet",
          "--threads", "2",        "--checkpoint-interval", "0"};
}

std::vector<std::string> resume_args(const fs::path& dir) {
  return {"tune", "--resume", dir.string(), "--quiet", "--threads", "2", "--checkpoint-interval",
          "0"};
}

/// Waits until `path` exists or the process ends; false on timeout.
bool wait_for(const fs::path& path, test::Process& process,
              milliseconds timeout = milliseconds(60'000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(path)) return true;
    if (!process.running()) return fs::exists(path);
    std::this_thread::sleep_for(milliseconds(2));
  }
  return false;
}

bool temporary_leftovers(const fs::path& dir) {
  for (const std::string& f : test::files_in(dir)) {
    if (f.find(".vssga-tmp-") != std::string::npos) return true;
  }
  return false;
}

/// A finished reference run of `config_text` in dir/name.
/// The command that continues a killed `tune` run in `killed`: --resume, or, when it was killed
/// before config.toml existed (the directory holds only the lock), the run again with --force.
std::vector<std::string> continue_args(const fs::path& config, const fs::path& killed) {
  if (fs::exists(killed / "config.toml")) return resume_args(killed);
  std::vector<std::string> args = tune_args(config, killed);
  args.push_back("--force");
  return args;
}

fs::path reference_run(const test::TempTree& dir, const std::string& name,
                       const std::string& config_text) {
  const fs::path config = dir.write(name + ".toml", config_text);
  const test::RunResult r = test::run_vssga(tune_args(config, dir.path() / name));
  REQUIRE_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  return dir.path() / name;
}

test::RunOptions limited_files(long blocks) {
  test::RunOptions options;
  options.file_size_limit_blocks = blocks;
  return options;
}

test::RunOptions with_environment(std::vector<std::string> environment) {
  test::RunOptions options;
  options.environment = std::move(environment);
  return options;
}

/// Mounts a tmpfs of `size` (root only); false where that is not possible.
bool mount_tmpfs(const fs::path& where, const char* options) {
  fs::create_directories(where);
  return ::geteuid() == 0 && ::mount("tmpfs", where.c_str(), "tmpfs", 0, options) == 0;
}

/// How many kills, starts and episodes a kill -9 campaign took.
struct KillTally {
  int kills = 0;
  int starts = 0;
  int episodes = 0;
};

/// Kill -9 episodes: a fresh directory, where `args_of(dir)` is started again and again and
/// killed at seeded random moments (uniform over 1.5 times `run_s`, an uninterrupted run's
/// time) until a start finishes; after every start every file on disk must be complete, and
/// after every episode `compare(dir)` checks the results and no temporary file may be left.
/// As many episodes as it takes to inject `kills_wanted` kills.
KillTally kill_episodes(const test::TempTree& dir, std::uint64_t seed, int kills_wanted,
                        double run_s,
                        const std::function<std::vector<std::string>(const fs::path&)>& args_of,
                        const std::function<void(const fs::path&)>& compare) {
  core::Rng rng(seed);  // seeded: the same kill moments on every run of the test
  KillTally tally;
  while (tally.kills < kills_wanted) {
    // Bounds against a loop without end only: an episode often finishes with one kill or none
    // (a resumed run is shorter than a whole one), so allow several episodes per wanted kill.
    REQUIRE(tally.episodes < 5 * kills_wanted);
    const fs::path killed = dir.path() / fmt::format("killed-{}", tally.episodes++);
    for (bool finished = false; !finished;) {
      REQUIRE(tally.starts < 20 * kills_wanted);
      ++tally.starts;
      test::Process process(args_of(killed));
      const auto delay = std::chrono::duration<double>(rng.uniform(0.0, 1.5) * run_s);
      const auto deadline = std::chrono::steady_clock::now() + delay;
      while (std::chrono::steady_clock::now() < deadline && process.running()) {
        std::this_thread::sleep_for(milliseconds(1));
      }
      const bool killed_now = process.running();
      if (killed_now) process.send(SIGKILL);
      const test::RunResult r = process.wait();
      INFO("start " << tally.starts << ": " << r.describe() << ": " << r.err);
      CHECK_FALSE(test::has_sanitizer_report(r.err));
      if (killed_now && r.signal == SIGKILL) {
        ++tally.kills;
      } else {
        REQUIRE(r.status == 0);
        finished = true;
      }
      // Whatever the moment of the kill: every file on disk is complete (and killed before it
      // created its directory, a run has left nothing at all).
      if (fs::exists(killed)) {
        const std::vector<std::string> bad = test::incomplete_files(killed);
        CHECK_MESSAGE(bad.empty(), fmt::format("{}", fmt::join(bad, "; ")));
      }
    }
    compare(killed);
    for (const std::string& f : test::files_in(killed)) {
      CHECK_MESSAGE(f.find(".vssga-tmp-") == std::string::npos,
                    "left over: " << f);  // a resume removes them
    }
  }
  return tally;
}

/// Waits until `signal`, sent to process `pid`, is no longer pending (Linux:
/// /proc/PID/status, ShdPnd): a thread has taken it and runs its handler. Two signals of one
/// kind sent before the first is taken merge into one (POSIX signals do not queue), which a
/// loaded machine makes likely; a test of a *second* signal waits for this first.
bool wait_until_taken(pid_t pid, int signal, milliseconds timeout = milliseconds(10'000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::uint64_t bit = std::uint64_t{1} << (signal - 1);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream status(fmt::format("/proc/{}/status", pid));
    if (!status) return false;  // gone
    std::uint64_t pending = bit;
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("ShdPnd:", 0) == 0) pending = std::stoull(line.substr(7), nullptr, 16);
    }
    if ((pending & bit) == 0) return true;
    std::this_thread::sleep_for(milliseconds(1));
  }
  return false;
}

}  // namespace

TEST_CASE(
    "faults: kill -9 at random moments, then resume: never a half-written file, same results") {
  test::TempTree dir("kill");
  const std::string config_text = test::tiny_tune_config(12, 8);
  const fs::path config = dir.write("c.toml", config_text);
  const auto start = std::chrono::steady_clock::now();
  const fs::path whole = reference_run(dir, "whole", config_text);
  const double run_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const auto args_of = [&](const fs::path& killed) { return continue_args(config, killed); };
  const KillTally t = kill_episodes(dir, 20240613, 10, run_s, args_of, [&](const fs::path& killed) {
    check_same_results(whole, killed);
  });
  MESSAGE("kill -9 faults injected: " << t.kills << " in " << t.episodes << " runs (" << t.starts
                                      << " starts; an uninterrupted run takes " << run_s << " s)");
}

#ifdef VSSGA_HAVE_PAGMO
TEST_CASE(
    "faults: kill -9 of pagmo baselines (sea, gaco) at random moments, then resume: never a "
    "half-written file, same results") {
  // sea checkpoints once a population's worth of evaluations has run (10 of its one-offspring
  // generations), so most kills land between two checkpoints; gaco evaluates in parallel.
  for (const char* algorithm : {"sea", "gaco"}) {
    INFO("algorithm " << std::string(algorithm));
    test::TempTree dir(fmt::format("kill-{}", algorithm));
    const std::string config_text = fmt::format(
        "[run]\ncases = [1]\nseed = 5\n\n[ga]\npopulation = 10\ngenerations = 8\nalgorithm = "
        "\"{}\"\n\n[trajectory]\ntotal_time_s = 0.5\nramp_time_s = 0.125\n",
        algorithm);
    const fs::path config = dir.write("c.toml", config_text);
    const auto start = std::chrono::steady_clock::now();
    const fs::path whole = reference_run(dir, "whole", config_text);
    const double run_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto args_of = [&](const fs::path& killed) { return continue_args(config, killed); };
    const KillTally t =
        kill_episodes(dir, 20260114, 6, run_s, args_of,
                      [&](const fs::path& killed) { check_same_results(whole, killed); });
    MESSAGE(std::string(algorithm)
            << ": kill -9 faults injected: " << t.kills << " in " << t.episodes << " runs ("
            << t.starts << " starts; an uninterrupted run takes " << run_s << " s)");
  }
}
#endif

namespace {

/// 4 tune runs of 6 generations (tiny_sweep.hpp): long enough to be killed in the middle.
const std::string kTinySweep = test::tiny_sweep_toml(6);

/// Sweep files that must be equal between sweeps: results.csv has the wall time column, its
/// twin results_deterministic.csv has not; run directories as for a tune run.
bool sweep_deterministic(const std::string& relative) {
  return relative != "results.csv" && relative.find(".sweep.lock") == std::string::npos &&
         deterministic(relative);
}

}  // namespace

TEST_CASE(
    "faults: kill -9 of a sweep at random moments, then the same command again: never a "
    "half-written file, same results") {
  test::TempTree dir("sweep-kill");
  const fs::path spec = dir.write("sweep.toml", kTinySweep);
  const auto sweep_args = [&](const fs::path& out) {
    return std::vector<std::string>{"sweep",      "--config", spec.string(), "--out",
                                    out.string(), "--quiet",  "--threads",   "2"};
  };
  const fs::path whole = dir.path() / "whole";
  const auto start = std::chrono::steady_clock::now();
  const test::RunResult reference = test::run_vssga(sweep_args(whole));
  REQUIRE_MESSAGE(reference.status == 0, reference.describe() << ": " << reference.err);
  const double run_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  REQUIRE(fs::exists(whole / "results_deterministic.csv"));
  const KillTally t = kill_episodes(
      dir, 20261213, 6, run_s, sweep_args,
      [&](const fs::path& killed) { check_same_results(whole, killed, sweep_deterministic); });
  MESSAGE("kill -9 faults injected into a sweep: "
          << t.kills << " in " << t.episodes << " sweeps (" << t.starts
          << " starts; an uninterrupted sweep takes " << run_s << " s)");
}

TEST_CASE(
    "faults: a sweep killed before it wrote its plan is resumed by the same command, its leftovers "
    "removed") {
  // What a kill -9 at the very start of a sweep leaves (found by the kill campaign above):
  // the lock, a complete or a half-written copy of the sweep file, an empty runs/.
  test::TempTree dir("sweep-early-kill");
  const fs::path spec = dir.write("sweep.toml", kTinySweep);
  const fs::path out = dir.path() / "sweep";
  fs::create_directories(out / "runs");
  std::ofstream(out / ".sweep.lock").flush();
  std::ofstream(out / "sweep.toml") << kTinySweep;
  std::ofstream(out / ".plan.csv.vssga-tmp-12345") << "run_index,id";
  const test::RunResult r = test::run_vssga(
      {"sweep", "--config", spec.string(), "--out", out.string(), "--quiet", "--threads", "2"});
  REQUIRE_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  CHECK(fs::exists(out / "results_deterministic.csv"));
  CHECK_FALSE(fs::exists(out / ".plan.csv.vssga-tmp-12345"));
  CHECK(test::incomplete_files(out).empty());

  // Anything else without a plan.csv is still not a sweep directory.
  const fs::path foreign = dir.path() / "foreign";
  fs::create_directories(foreign);
  std::ofstream(foreign / "notes.txt") << "mine";
  const test::RunResult refused =
      test::run_vssga({"sweep", "--config", spec.string(), "--out", foreign.string(), "--quiet"});
  CHECK(refused.status == 2);
  CHECK(refused.err.find("(not empty, no plan.csv)") != std::string::npos);
}

/// Every regular file under `dir` with its bytes: what a refused command must leave as it was.
std::map<std::string, std::string> contents_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const std::string& f : test::files_in(dir)) out[f] = test::read_file(dir / f);
  return out;
}

TEST_CASE(
    "faults: a finished run with a file missing or unreadable is never counted as done: tune "
    "refuses it naming the file, a sweep runs it again") {
  test::TempTree dir("damaged");
  SUBCASE("tune --resume and tune --force refuse a finished case without one of its files") {
    const fs::path run = reference_run(dir, "run", test::tiny_tune_config(8, 3));
    // Each file a finished case holds besides best.json, the plots and their data aside; one
    // missing, and one that is a directory instead of a file.
    for (const char* name : {"history.csv", "transitions.csv", "timing.csv", "history.csv/"}) {
      const std::string file(name);
      const bool as_directory = file.back() == '/';
      const fs::path path = run / "case1" / (as_directory ? file.substr(0, file.size() - 1) : file);
      const std::string bytes = test::read_file(path);
      fs::remove(path);
      if (as_directory) fs::create_directory(path);
      const std::map<std::string, std::string> before = contents_of(run);
      INFO("file " << name);
      for (const bool force : {false, true}) {
        std::vector<std::string> args =
            force ? tune_args(dir.path() / "run.toml", run) : resume_args(run);
        if (force) args.push_back("--force");
        const test::RunResult r = test::run_vssga(args);
        CHECK(r.status == 2);
        CHECK(r.err == fmt::format("vssga: error: {}: expected a file of the finished case (its "
                                   "best.json is there), found none: the case is damaged; "
                                   "remove the directory \"{}\" to run it again\n",
                                   path.string(), (run / "case1").string()));
        CHECK(contents_of(run) == before);  // refused before anything is written
      }
      if (as_directory) fs::remove(path);
      std::ofstream(path, std::ios::binary) << bytes;
    }
    // The plots' data is not a result: without best_trajectory.csv (as in a study committed
    // under docs/study/) the case is still finished, and a resume leaves it as it is.
    const fs::path trajectory = run / "case1" / "best_trajectory.csv";
    fs::remove(trajectory);
    const std::map<std::string, std::string> kept = contents_of(run);
    const test::RunResult finished = test::run_vssga(resume_args(run));
    CHECK_MESSAGE(finished.status == 0, finished.err);
    CHECK(contents_of(run) == kept);
    // Once the damaged case is removed, a resume runs it again, to the same files.
    fs::remove_all(run / "case1");
    const fs::path whole = reference_run(dir, "whole", test::tiny_tune_config(8, 3));
    const test::RunResult again = test::run_vssga(resume_args(run));
    REQUIRE_MESSAGE(again.status == 0, again.err);
    check_same_results(whole, run);
  }
  SUBCASE("a sweep reruns a damaged run, with and without --force, to the same results") {
    const std::string sweep = test::tiny_sweep_toml(3);
    const fs::path spec = dir.write("sweep.toml", sweep);
    const auto sweep_args = [&](const fs::path& out) {
      return std::vector<std::string>{"sweep",      "--config", spec.string(), "--out",
                                      out.string(), "--quiet",  "--threads",   "2"};
    };
    const fs::path whole = dir.path() / "whole";
    REQUIRE(test::run_vssga(sweep_args(whole)).status == 0);
    const fs::path out = dir.path() / "out";
    REQUIRE(test::run_vssga(sweep_args(out)).status == 0);
    const fs::path runs = out / "runs";
    std::vector<fs::path> run_dirs;
    for (const auto& entry : fs::directory_iterator(runs)) run_dirs.push_back(entry.path());
    std::sort(run_dirs.begin(), run_dirs.end());
    REQUIRE(run_dirs.size() == 4);
    const auto case_of = [](const fs::path& run_dir) {
      for (const auto& entry : fs::directory_iterator(run_dir)) {
        if (entry.is_directory()) return entry.path();
      }
      return fs::path();
    };
    // The damage: a history.csv removed, a transitions.csv removed, a history of its header
    // only, a best.json cut short.
    const auto damage = [&] {
      fs::remove(case_of(run_dirs[0]) / "history.csv");
      fs::remove(case_of(run_dirs[1]) / "transitions.csv");
      const fs::path history = case_of(run_dirs[2]) / "history.csv";
      const std::string text = test::read_file(history);
      std::ofstream(history, std::ios::binary | std::ios::trunc)
          << text.substr(0, text.find('\n') + 1);
      const fs::path best = case_of(run_dirs[3]) / "best.json";
      const std::string json = test::read_file(best);
      std::ofstream(best, std::ios::binary | std::ios::trunc) << json.substr(0, json.size() / 2);
    };
    for (const bool force : {false, true}) {
      INFO("--force " << force);
      damage();
      std::vector<std::string> args = sweep_args(out);
      if (force) args.push_back("--force");
      const test::RunResult r = test::run_vssga(args);
      REQUIRE_MESSAGE(r.status == 0, r.err);
      for (const fs::path& run_dir : run_dirs) {
        CHECK(r.err.find(fmt::format("sweep: {} is damaged (", run_dir.string())) !=
              std::string::npos);
      }
      CHECK(r.err.find("removed, run again") != std::string::npos);
      check_same_results(whole, out, sweep_deterministic);
      CHECK(test::read_file(out / "results_deterministic.csv") ==
            test::read_file(whole / "results_deterministic.csv"));
    }
  }
}

TEST_CASE(
    "faults: a sweep or merge refused (another plan, runs/ a file, a link or FIFO to merge) exits "
    "2 naming the path, and leaves every directory as it was") {
  test::TempTree dir("sweep-refusals");
  const fs::path spec = dir.write("sweep.toml", kTinySweep);
  std::string changed_text = kTinySweep;
  changed_text.replace(changed_text.find("generations = 6"), 15, "generations = 5");
  const fs::path changed = dir.write("changed.toml", changed_text);
  const auto sweep_args = [&](const fs::path& config, const fs::path& out) {
    return std::vector<std::string>{"sweep",      "--config", config.string(), "--out",
                                    out.string(), "--quiet",  "--threads",     "2"};
  };
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  REQUIRE(test::run_vssga(sweep_args(spec, a)).status == 0);
  REQUIRE(test::run_vssga(sweep_args(changed, b)).status == 0);
  const auto a_before = contents_of(a);

  // sweep --config CHANGED --out DIR: refused before sweep.toml and plan.csv are touched.
  const test::RunResult other_plan = test::run_vssga(sweep_args(changed, a));
  CHECK(other_plan.status == 2);
  CHECK(other_plan.err.find("vssga: error: --out: expected a sweep directory of this plan (or "
                            "--force") == 0);
  CHECK(other_plan.err.find("\"" + a.string() +
                            "\" holds a sweep of another plan: run "
                            "0000-case1-seed1-vss_on has another configuration") !=
        std::string::npos);
  CHECK(contents_of(a) == a_before);
  // sweep merge OUT of another plan: refused without --force, nothing written.
  const test::RunResult merge_other =
      test::run_vssga({"sweep", "merge", a.string(), b.string(), "--quiet"});
  CHECK(merge_other.status == 2);
  CHECK(merge_other.err.find("OUT: expected a sweep directory of this plan") != std::string::npos);
  CHECK(contents_of(a) == a_before);
  // --threads and --jobs: the bounds of tune.
  for (const char* flag : {"--threads", "--jobs"}) {
    const test::RunResult r = test::run_vssga(
        {"sweep", "--config", spec.string(), "--out", (dir.path() / "c").string(), flag, "100000"});
    CHECK(r.status == 2);
    // Checked by CLI11 like tune's, so its usage hint follows.
    CHECK(r.err == fmt::format("vssga: error: {}: expected an integer in 0..1024, found 100000 "
                               "(vssga <command> --help lists the options)\n",
                               flag));
    CHECK_FALSE(fs::exists(dir.path() / "c"));
  }

  // A merge of a run directory holding a FIFO or a dangling symlink: refused by name before
  // OUT is created, no temporary directory anywhere.
  const fs::path run = b / "runs" / "0001-case1-seed1-vss_off" / "case1";
  const fs::path merged = dir.path() / "merged";
  REQUIRE(::mkfifo((run / "fifo").c_str(), 0600) == 0);
  const test::RunResult fifo = test::run_vssga({"sweep", "merge", merged.string(), b.string()});
  CHECK(fifo.status == 2);
  CHECK(fifo.err.find("\"" + (run / "fifo").string() + "\" is a FIFO") != std::string::npos);
  fs::remove(run / "fifo");
  fs::create_symlink(dir.path() / "nowhere", run / "dangling");
  fs::create_symlink("/etc/passwd", run / "passwd");
  const test::RunResult link = test::run_vssga({"sweep", "merge", merged.string(), b.string()});
  CHECK(link.status == 2);
  CHECK(link.err.find("never follows symbolic links") != std::string::npos);
  CHECK(link.err.find("\" is a symbolic link") != std::string::npos);
  CHECK_FALSE(fs::exists(merged));
  CHECK_FALSE(temporary_leftovers(b));

  // DIR/runs made a file: exit 2 naming it, not a raw "filesystem error".
  fs::remove_all(a / "runs");
  std::ofstream(a / "runs") << "x";
  const auto a_broken = contents_of(a);
  const test::RunResult runs_file = test::run_vssga(sweep_args(spec, a));
  CHECK(runs_file.status == 2);
  CHECK(runs_file.err ==
        "vssga: error: --out: expected a sweep directory whose runs/ is a "
        "directory, found \"" +
            (a / "runs").string() + "\" is a file\n");
  CHECK(contents_of(a) == a_broken);
}

TEST_CASE(
    "faults: SIGINT and SIGTERM stop a sweep with exit 130, and the same command again finishes it "
    "with the same results") {
  test::TempTree dir("sweep-signals");
  const fs::path spec = dir.write("sweep.toml", kTinySweep);
  const auto sweep_args = [&](const fs::path& out) {
    return std::vector<std::string>{"sweep",   "--config",  spec.string(), "--out",  out.string(),
                                    "--quiet", "--threads", "1",           "--jobs", "1"};
  };
  const fs::path whole = dir.path() / "whole";
  REQUIRE(test::run_vssga(sweep_args(whole)).status == 0);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << signal);
    const fs::path out = dir.path() / fmt::format("stopped-{}", signal);
    test::Process process(sweep_args(out));
    // Stopped while its first run is under way: that run has a checkpoint and no result.
    REQUIRE(
        wait_for(out / "runs" / "0000-case1-seed1-vss_on" / "case1" / "checkpoint.vck", process));
    process.send(signal);
    const test::RunResult r = process.wait();
    INFO(r.describe() << ": " << r.err);
    CHECK(r.status == 130);
    CHECK(test::incomplete_files(out).empty());
    const test::RunResult resumed = test::run_vssga(sweep_args(out));
    REQUIRE_MESSAGE(resumed.status == 0, resumed.err);
    CHECK(test::read_file(out / "results_deterministic.csv") ==
          test::read_file(whole / "results_deterministic.csv"));
    for (const std::string& f : test::files_in(whole)) {
      if (f.find("history.csv") == std::string::npos && f.find("best.json") == std::string::npos)
        continue;
      INFO("file " << f);
      CHECK(test::read_file(out / f) == test::read_file(whole / f));
    }
  }
}

TEST_CASE("faults: SIGINT and SIGTERM stop after the generation with a checkpoint and exit 130") {
  test::TempTree dir("signals");
  const std::string config_text = test::tiny_tune_config(12, 40);
  const fs::path whole = reference_run(dir, "whole", config_text);
  const fs::path config = dir.write("c.toml", config_text);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << signal);
    const fs::path out = dir.path() / fmt::format("stopped-{}", signal);
    std::vector<std::string> args = tune_args(config, out);
    args.erase(std::find(args.begin(), args.end(), "--quiet"));  // we want the stop message
    test::Process process(args);
    REQUIRE(wait_for(out / "case1" / "checkpoint.vck", process));
    process.send(signal);
    const test::RunResult r = process.wait();
    INFO(r.out << r.err);
    CHECK(r.status == 130);
    // Logs and warnings go to stderr; stdout carries data only (nothing, for a stopped run).
    CHECK(r.err.find("stopped after generation") != std::string::npos);
    CHECK(r.err.find("resume with: vssga tune --resume " + out.string()) != std::string::npos);
    CHECK(r.out.empty());
    CHECK(fs::exists(out / "case1" / "checkpoint.vck"));
    CHECK(fs::exists(out / "case1" / "history.csv"));
    CHECK_FALSE(fs::exists(out / "case1" / "best.json"));
    CHECK(test::incomplete_files(out).empty());
    const test::RunResult resumed = test::run_vssga(resume_args(out));
    REQUIRE_MESSAGE(resumed.status == 0, resumed.err);
    check_same_results(whole, out);
  }
}

TEST_CASE("faults: a second SIGINT exits at once, the last checkpoint intact") {
  test::TempTree dir("double-sigint");
  // The second signal must arrive while the first is being honoured. A stop gives up the
  // generation in hand but waits for the simulation each thread holds: simulations of about
  // 0.3 s, one at a time per thread (--lanes 1), give the second signal that long. The first
  // goes 30 ms into generation 1 (after generation 0's checkpoint).
  const fs::path config = dir.write("c.toml", test::slow_tune_config(6, 50));
  const fs::path out = dir.path() / "run";
  std::vector<std::string> args = tune_args(config, out);
  args.insert(args.end(), {"--lanes", "1"});
  test::Process process(args);
  REQUIRE(wait_for(out / "case1" / "checkpoint.vck", process));
  std::this_thread::sleep_for(milliseconds(30));
  process.send(SIGINT);
  REQUIRE(wait_until_taken(process.pid(), SIGINT));
  process.send(SIGINT);
  const test::RunResult r = process.wait();
  INFO(r.err);
  CHECK(r.status == 130);
  CHECK(r.err.find("second interrupt: exiting now") != std::string::npos);
  CHECK(test::incomplete_files(out).empty());
  const std::string hash =
      app::config_hash(app::parse_tune_config(test::read_file(out / "config.toml"), "c"));
  CHECK_NOTHROW((void)app::read_checkpoint(out / "case1" / "checkpoint.vck", {hash, 1}));
}

TEST_CASE(
    "faults: a full disk stops the run naming the file, and resumed with space gives the same "
    "results") {
  test::TempTree dir("full-disk");
  const std::string config_text = test::tiny_tune_config(12, 8);
  const fs::path whole = reference_run(dir, "whole", config_text);
  const fs::path config = dir.write("c.toml", config_text);

  SUBCASE("a 64 KiB tmpfs (root), remounted larger for the resume") {
    const fs::path disk = dir.path() / "disk";
    if (!mount_tmpfs(disk, "size=64k")) {
      MESSAGE("no tmpfs mount here (needs root and CAP_SYS_ADMIN); the ulimit -f case covers it");
      return;
    }
    struct Unmount {
      fs::path path;
      ~Unmount() { ::umount2(path.c_str(), MNT_DETACH); }
    } unmount{disk};
    const fs::path out = disk / "run";
    const test::RunResult r = test::run_vssga(tune_args(config, out));
    INFO(r.err);
    CHECK(r.status == 2);
    // Where the disk fills depends on how often checkpoints are written: in the GA, or after
    // it, where the plots first warn that their images are incomplete. The run's last word is
    // the error naming the file it could not write.
    CHECK(last_line(r.err).rfind("vssga: error: cannot write '" + out.string(), 0) == 0);
    CHECK(last_line(r.err).find("No space left on device") != std::string::npos);
    CHECK(test::incomplete_files(out).empty());
    REQUIRE(::mount("tmpfs", disk.c_str(), "tmpfs", MS_REMOUNT, "size=16m") == 0);
    const test::RunResult resumed = test::run_vssga(resume_args(out));
    REQUIRE_MESSAGE(resumed.status == 0, resumed.err);
    check_same_results(whole, out);
    CHECK_FALSE(temporary_leftovers(out));
  }
  SUBCASE("a file-size limit (ulimit -f 24: 12 KiB), lifted for the resume") {
    const fs::path out = dir.path() / "limited";
    const test::RunResult r = test::run_vssga(tune_args(config, out), limited_files(24));
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.rfind("vssga: error: cannot write '" + out.string(), 0) == 0);
    CHECK(r.err.find("File too large") != std::string::npos);
    CHECK(test::incomplete_files(out).empty());
    const test::RunResult resumed = test::run_vssga(resume_args(out));
    REQUIRE_MESSAGE(resumed.status == 0, resumed.err);
    check_same_results(whole, out);
    CHECK_FALSE(temporary_leftovers(out));
  }
}

TEST_CASE("faults: an output directory that cannot be written is refused before any work") {
  test::TempTree dir("unwritable");
  const fs::path config = dir.write("c.toml", test::tiny_tune_config());
  const fs::path ro = dir.path() / "ro";
  std::string reason;
  bool mounted = false;
  if (::geteuid() == 0) {
    // Permission bits do not stop root: a read-only file system does.
    mounted = mount_tmpfs(ro, "size=64k") &&
              ::mount("tmpfs", ro.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=64k") == 0;
    reason = "Read-only file system";
    if (!mounted) {
      MESSAGE("root without mount rights: nothing here is unwritable for us; skipped");
      return;
    }
  } else {
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    reason = "Permission denied";
  }
  struct Unmount {
    fs::path path;
    bool active;
    ~Unmount() {
      if (active) ::umount2(path.c_str(), MNT_DETACH);
    }
  } unmount{ro, mounted};
  const fs::path out = ro / "run";
  const test::RunResult r = test::run_vssga(tune_args(config, out));
  CHECK(r.status == 2);
  CHECK(r.err ==
        fmt::format(
            "vssga: error: --out: expected a directory that can be created, found \"{}\" ({})\n",
            out.string(), reason));
}

TEST_CASE(
    "faults: a second process on a running directory is refused, and after kill -9 the lock is "
    "gone") {
  test::TempTree dir("lock");
  const fs::path config = dir.write("c.toml", test::tiny_tune_config(200, 50));
  const fs::path out = dir.path() / "run";
  test::Process first(tune_args(config, out));
  REQUIRE(wait_for(out / "case1" / "checkpoint.vck", first));
  const test::RunResult second = test::run_vssga(resume_args(out));
  CHECK(second.status == 2);
  CHECK(second.err ==
        fmt::format("vssga: error: run directory: expected a run directory that no other "
                    "vssga process is using, found \"{}\" is locked by a running vssga "
                    "(Resource temporarily unavailable)\n",
                    out.string()));
  first.send(SIGKILL);
  CHECK(first.wait().signal == SIGKILL);
  // The kernel dropped the lock with the process: a resume is accepted (and stopped at once).
  const test::RunResult third = test::run_vssga(
      {"tune", "--resume", out.string(), "--quiet", "--stop-after-generation", "0"});
  CHECK_MESSAGE(third.status == 130, third.err);
}

TEST_CASE(
    "faults: checkpoints of another version or configuration, truncated or corrupted, are "
    "refused") {
  test::TempTree dir("checkpoints");
  const fs::path config = dir.write("c.toml", test::tiny_tune_config(12, 8));
  const fs::path run = dir.path() / "run";
  std::vector<std::string> stop = tune_args(config, run);
  stop.insert(stop.end(), {"--stop-after-generation", "3"});
  REQUIRE(test::run_vssga(stop).status == 130);
  const fs::path checkpoint = run / "case1" / "checkpoint.vck";
  const std::string original = test::read_file(checkpoint);
  const std::string config_toml = test::read_file(run / "config.toml");
  const std::string hash = app::config_hash(app::parse_tune_config(config_toml, "c"));
  const std::string header = original.substr(0, original.find('\n'));
  const std::string body = original.substr(header.size() + 1, original.size() - header.size() - 2);
  const std::string name = "vssga: error: checkpoint " + checkpoint.string() + ": ";

  const auto resume_with = [&](const std::string& text) {
    std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << text;
    return test::run_vssga(resume_args(run));
  };
  const auto first_line = [](const std::string& err) { return err.substr(0, err.find('\n')); };

  SUBCASE("another version") {
    std::string text = original;
    text.replace(text.find(VSSGA_VERSION_STRING), std::string(VSSGA_VERSION_STRING).size(),
                 "0.0.9");
    const test::RunResult r = resume_with(text);
    CHECK(r.status == 2);
    CHECK(first_line(r.err) == name + "expected a checkpoint of version " VSSGA_VERSION_STRING
                                      ", found 0.0.9");
  }
  SUBCASE("another configuration (config.toml edited)") {
    std::string edited = config_toml;
    edited.replace(edited.find("seed = 3"), 8, "seed = 4");
    std::ofstream(run / "config.toml", std::ios::trunc) << edited;
    const std::string new_hash = app::config_hash(app::parse_tune_config(edited, "c"));
    const test::RunResult r = test::run_vssga(resume_args(run));
    CHECK(r.status == 2);
    CHECK(first_line(r.err) ==
          fmt::format("{}expected a checkpoint of this configuration (hash {}), found hash {}",
                      name, new_hash, hash));
  }
  SUBCASE("truncated at any length") {
    for (const std::size_t length : {std::size_t{0}, std::size_t{10}, header.size(),
                                     header.size() + 1, original.size() / 2, original.size() - 2}) {
      INFO("length " << length);
      const test::RunResult r = resume_with(original.substr(0, length));
      CHECK(r.status == 2);
      CHECK(first_line(r.err).rfind(name + "expected ", 0) == 0);
      CHECK_FALSE(test::has_sanitizer_report(r.err));
    }
    const test::RunResult r = resume_with(original.substr(0, original.size() / 2));
    CHECK(first_line(r.err).find("(the file is truncated or corrupted)") != std::string::npos);
  }
  SUBCASE("one corrupted byte anywhere in the state") {
    core::Rng rng(7);
    for (int i = 0; i < 6; ++i) {
      std::string text = original;
      const std::size_t at = header.size() + 1 + rng.uniform_index(body.size());
      text[at] = static_cast<char>(text[at] ^ 0x01);
      const test::RunResult r = resume_with(text);
      CHECK(r.status == 2);
      CHECK(first_line(r.err).find("(the file is truncated or corrupted)") != std::string::npos);
    }
  }
  SUBCASE("a header that is not JSON, or not an object") {
    const test::RunResult r = resume_with("garbage\n" + body + "\n");
    CHECK(r.status == 2);
    CHECK(first_line(r.err).rfind(name + "expected a JSON header, found ", 0) == 0);
    const test::RunResult s = resume_with("[1, 2]\n" + body + "\n");
    CHECK(s.status == 2);
    CHECK(first_line(s.err) == name + "expected format vssga-checkpoint-3, found none");
  }
  SUBCASE("a state edited with a matching checksum: NaN cost, wrong sizes") {
    nlohmann::json state = nlohmann::json::parse(body);
    state["population"][0]["result"][0] = "7ff8000000000000";  // NaN
    const test::RunResult r = resume_with(app::checkpoint_file_text(state.dump(), {hash, 1}));
    CHECK(r.status == 2);
    CHECK(first_line(r.err) == name +
                                   "expected a GA state of this configuration, found GaState does "
                                   "not fit the GA configuration: individual not finite");
    nlohmann::json small = nlohmann::json::parse(body);
    small["population"].erase(0);
    const test::RunResult s = resume_with(app::checkpoint_file_text(small.dump(), {hash, 1}));
    CHECK(s.status == 2);
    CHECK(first_line(s.err) == name +
                                   "expected a GA state of this configuration, found GaState does "
                                   "not fit the GA configuration: population size");
    nlohmann::json typed = nlohmann::json::parse(body);
    typed["next_generation"] = 1e300;
    const test::RunResult t = resume_with(app::checkpoint_file_text(typed.dump(), {hash, 1}));
    CHECK(t.status == 2);
    CHECK(first_line(t.err) ==
          name + "expected a complete GA state, found expected an integer, found number");
  }
  SUBCASE("a finished case of another configuration") {
    std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << original;
    REQUIRE(test::run_vssga(resume_args(run)).status == 0);
    std::string edited = config_toml;
    edited.replace(edited.find("seed = 3"), 8, "seed = 4");
    std::ofstream(run / "config.toml", std::ios::trunc) << edited;
    const test::RunResult r = test::run_vssga(resume_args(run));
    CHECK(r.status == 2);
    CHECK(first_line(r.err) ==
          fmt::format(
              "vssga: error: {}: expected a case of this configuration (hash {}), found hash {}",
              (run / "case1" / "best.json").string(),
              app::config_hash(app::parse_tune_config(edited, "c")), hash));
  }
}

TEST_CASE("faults: without gnuplot a run still finishes, with a warning, and the same results") {
  test::TempTree dir("no-gnuplot");
  const std::string config_text = test::tiny_tune_config(12, 8);
  const fs::path whole = reference_run(dir, "whole", config_text);
  const fs::path config = dir.write("c.toml", config_text);
  const fs::path out = dir.path() / "bare";
  const test::RunResult r =
      test::run_vssga(tune_args(config, out), with_environment({"PATH=/nonexistent"}));
  CHECK_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  CHECK(r.err.find("not rendered") != std::string::npos);  // warnings go to stderr
  check_same_results(whole, out);
}

TEST_CASE("faults: memory stays within the documented bound (up to 1.5 KiB per evaluation)") {
#if defined(VSSGA_SANITIZED)
  MESSAGE("skipped under sanitizers: their shadow memory is not the program's");
#else
  // 5 generations of a 0.1 s motion, with 1000 and 4000 individuals: 5000 and 20000
  // evaluations. A large population is the worst case per evaluation (its JSON document in the
  // checkpoint grows with it, on top of the cache); the difference of the two peaks is what
  // each further evaluation costs, whatever the fixed part on this machine.
  test::TempTree dir("memory");
  const auto peak_rss_kib = [&](int population) {
    const fs::path config = dir.write(
        fmt::format("c{}.toml", population),
        fmt::format(
            "[run]\ncases = [1]\n[ga]\npopulation = {}\ngenerations = 4\n"
            "[trajectory]\ntotal_time_s = 0.1\nramp_time_s = 0.05\nsample_period_s = 0.002\n",
            population));
    const test::RunResult r =
        test::run_vssga(tune_args(config, dir.path() / fmt::format("run{}", population)));
    REQUIRE_MESSAGE(r.status == 0, r.err);
    return static_cast<double>(r.max_rss_kib);
  };
  constexpr double kKibPerEvaluation = 1.5;
  const double small = peak_rss_kib(1000);
  const double large = peak_rss_kib(4000);
  const double slope_kib = (large - small) / 15000;
  MESSAGE("peak RSS " << small << " KiB for 5000 evaluations, " << large << " KiB for 20000: "
                      << slope_kib << " KiB per evaluation (bound " << kKibPerEvaluation << ")");
  CHECK(slope_kib <= kKibPerEvaluation);
  CHECK(small <= 32 * 1024 + kKibPerEvaluation * 5000);
  CHECK(large <= 32 * 1024 + kKibPerEvaluation * 20000);
#endif
}

TEST_CASE(
    "faults: under any memory limit a sweep or a tune run ends with its results or a named "
    "memory or threads error, never abort") {
#if defined(VSSGA_SANITIZED)
  MESSAGE("skipped in sanitizer builds: the executable keeps the sanitizers' operator new");
#else
  // Where memory runs out under ulimit -v: the evaluator's threads that cannot start (oneTBB
  // starts the later ones from its own workers, in noexcept code: app/terminate_handler.cpp),
  // a run's allocation (then nlohmann::json's destructor allocates while the error unwinds:
  // app/unwinding_memory.cpp), or nowhere. Before those two files, on the project's machine,
  // 6 of the sweep's limits below ended in abort (exit 134), 9 of the 2-thread tune's in exit 1
  // and of the 8-thread tune's 17 limits 3 in exit 1 and 6 in abort.
  test::TempTree dir("memory-limits");
  const fs::path spec = dir.write("sweep.toml", test::tiny_sweep_toml(3));
  const fs::path config = dir.write("c.toml", test::tiny_tune_config(12, 4));
  struct Outcomes {
    int finished = 0, out_of_memory = 0, threads = 0;
  };
  const auto scan = [&](const std::string& name, long from_mib, long to_mib, long step_mib,
                        const std::vector<std::string>& args) {
    Outcomes seen;
    for (long limit_mib = from_mib; limit_mib <= to_mib; limit_mib += step_mib) {
      test::RunOptions options;
      options.memory_limit_kib = limit_mib * 1024;
      std::vector<std::string> argv = args;
      argv.insert(argv.end(),
                  {"--out", (dir.path() / fmt::format("{}{}", name, limit_mib)).string()});
      const test::RunResult r = test::run_vssga(argv, options);
      INFO(name << " under ulimit -v " << limit_mib * 1024 << ": " << r.describe() << ": "
                << r.err);
      REQUIRE(r.signal == 0);
      REQUIRE((r.status == 0 || r.status == 2));
      if (r.status == 0) {
        ++seen.finished;
      } else if (r.err.find("threads: expected memory and processes") != std::string::npos) {
        ++seen.threads;
      } else {
        // vssga tune's own message, or a sweep's failed run.
        CHECK((r.err.find("memory: expected enough memory") != std::string::npos ||
               r.err.find("out of memory (std::bad_alloc") != std::string::npos));
        ++seen.out_of_memory;
      }
    }
    MESSAGE(name << ": " << seen.finished << " limits finished, " << seen.out_of_memory
                 << " ran out of memory, " << seen.threads << " could not start threads");
    return seen;
  };
  // One job and one thread, so that where memory runs out repeats from run to run.
  const Outcomes sweep =
      scan("sweep", 18, 40, 1,
           {"sweep", "--config", spec.string(), "--quiet", "--jobs", "1", "--threads", "1"});
  // The scan must reach each ending, or it tests nothing.
  CHECK(sweep.finished > 0);
  CHECK(sweep.out_of_memory > 0);
  const Outcomes two =
      scan("tune2-", 16, 30, 1, {"tune", "--config", config.string(), "--quiet", "--threads", "2"});
  CHECK(two.finished > 0);
  CHECK(two.threads > 0);
  const Outcomes eight =
      scan("tune8-", 16, 80, 4, {"tune", "--config", config.string(), "--quiet", "--threads", "8"});
  CHECK(eight.finished > 0);
  CHECK(eight.threads > 0);
#endif
}
