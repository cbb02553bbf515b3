// Hostile inputs and faults of the second round (docs/RELIABILITY.md): every write to stdout
// checked, non-regular files refused before reading, checkpoints that belong elsewhere
// refused, everything validated before anything is written, verify against the whole golden
// set, and a directory left by a run killed at its very start treated as empty.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cli_driver.hpp"

namespace fs = std::filesystem;
using vssga::test::RunResult;
using vssga::test::TempTree;

namespace {

/// Exit status of `vssga <arguments>` with stdout sent to /dev/full (stderr kept in `err`).
int status_onto_full_device(const std::string& arguments, const fs::path& err) {
  const std::string command = fmt::format("'{}' {} > /dev/full 2> '{}'",
                                          vssga::test::vssga_binary(), arguments, err.string());
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string tune_config_with_cases(const std::string& cases, int seed = 3) {
  std::string text = vssga::test::tiny_tune_config(12, 8, seed);
  text.replace(text.find("cases = [1]"), 11, "cases = " + cases);
  return text;
}

/// Every file under `dir` with its bytes: two snapshots equal means nothing was written.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& f : vssga::test::files_in(dir)) {
    files[f] = vssga::test::read_file(dir / f);
  }
  return files;
}

/// A run of `config_text` stopped (exit 130, checkpoints written) after generation 2 of its
/// last case.
fs::path stopped_run(const TempTree& dir, const std::string& name, const std::string& config_text) {
  const fs::path config = dir.write(name + ".toml", config_text);
  const fs::path out = dir.path() / name;
  const RunResult r =
      vssga::test::run_vssga({"tune", "--config", config.string(), "--out", out.string(), "--quiet",
                              "--threads", "2", "--stop-after-generation", "2"});
  REQUIRE_MESSAGE(r.status == 130, r.describe() << ": " << r.err);
  return out;
}

}  // namespace

TEST_CASE("hostile: every command that prints data fails with exit 2 when stdout is full") {
  TempTree dir("hostile-stdout");
  const fs::path err = dir.path() / "err.txt";
  const fs::path sweep = dir.write("s.toml", "[axes]\ncase = [1, 2]\nseed = [1, 2]\n");
  for (const std::string& arguments :
       {std::string("tune --print-config"), std::string("dynamics --pose qz"),
        std::string("simulate --case 1 --json"), std::string("--version"),
        std::string("tune --help"), "sweep --config '" + sweep.string() + "' --print-plan"}) {
    CAPTURE(arguments);
    CHECK(status_onto_full_device(arguments, err) == 2);
    CHECK(vssga::test::read_file(err).find(
              "vssga: error: standard output: expected a writable output, found No space left "
              "on device") != std::string::npos);
  }
}

TEST_CASE("hostile: a FIFO given as any input file is refused by name without blocking") {
  TempTree dir("hostile-fifo");
  const fs::path fifo = dir.path() / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  vssga::test::RunOptions quick;
  quick.timeout = std::chrono::milliseconds(20'000);
  const std::vector<std::pair<std::vector<std::string>, std::string>> inputs = {
      {{"tune", "--config", fifo.string(), "--print-config"}, "--config"},
      {{"dynamics", "--pose", "qz", "--robot", fifo.string()}, "--robot"},
      {{"sweep", "--config", fifo.string(), "--print-plan"}, "--config"}};
  for (const auto& input : inputs) {
    const std::vector<std::string>& args = input.first;
    const std::string& argument = input.second;
    const RunResult r = vssga::test::run_vssga(args, quick);
    CAPTURE(args[0]);
    CHECK_FALSE(r.timed_out);
    CHECK(r.status == 2);
    CHECK(r.err == fmt::format("vssga: error: {}: expected a regular file, found \"{}\" (a FIFO)\n",
                               argument, fifo.string()));
  }
}

TEST_CASE("hostile: a checkpoint copied from another case is refused, nothing written") {
  TempTree dir("hostile-case-checkpoint");
  // Stopped in case 1 of two; its checkpoint moved to where case 2's would be.
  const fs::path run = stopped_run(dir, "two", tune_config_with_cases("[1, 2]"));
  REQUIRE(fs::exists(run / "case1" / "checkpoint.vck"));
  fs::create_directories(run / "case2");
  fs::rename(run / "case1" / "checkpoint.vck", run / "case2" / "checkpoint.vck");
  const auto before = snapshot(run);
  const RunResult r = vssga::test::run_vssga({"tune", "--resume", run.string(), "--quiet"});
  CHECK(r.status == 2);
  CHECK(r.err.find("expected a checkpoint of case 2, found case 1") != std::string::npos);
  CHECK(snapshot(run) == before);
}

TEST_CASE("hostile: a refused tune leaves the directory byte-identical") {
  TempTree dir("hostile-validate-first");
  const fs::path run = stopped_run(dir, "run", tune_config_with_cases("[1]"));
  const auto before = snapshot(run);
  SUBCASE("--force with another seed") {
    const fs::path config = dir.write("seed2.toml", tune_config_with_cases("[1]", 2));
    const RunResult r = vssga::test::run_vssga(
        {"tune", "--config", config.string(), "--out", run.string(), "--force", "--quiet"});
    CHECK(r.status == 2);
    CHECK(r.err.find("expected a checkpoint of this configuration") != std::string::npos);
  }
  SUBCASE("--resume after config.toml was emptied") {
    { std::ofstream(run / "config.toml", std::ios::trunc); }
    const auto emptied = snapshot(run);
    const RunResult r = vssga::test::run_vssga({"tune", "--resume", run.string(), "--quiet"});
    CHECK(r.status == 2);
    CHECK(snapshot(run) == emptied);
    return;
  }
  CHECK(snapshot(run) == before);
  // And the stopped run still resumes.
  const RunResult resumed =
      vssga::test::run_vssga({"tune", "--resume", run.string(), "--quiet", "--threads", "2"});
  CHECK_MESSAGE(resumed.status == 0, resumed.err);
}

TEST_CASE("hostile: a directory left by a run killed at its start is treated as empty") {
  TempTree dir("hostile-early-kill");
  const fs::path config = dir.write("c.toml", tune_config_with_cases("[1]"));
  const fs::path out = dir.write("run/.vssga.lock", "");
  (void)dir.write("run/.config.toml.vssga-tmp-12345", "[run]\n");
  const RunResult r = vssga::test::run_vssga(
      {"tune", "--config", config.string(), "--out", (dir.path() / "run").string(), "--quiet"});
  CHECK_MESSAGE(r.status == 0, r.err);
  CHECK(fs::exists(out.parent_path() / "case1" / "best.json"));
  CHECK_FALSE(fs::exists(out.parent_path() / ".config.toml.vssga-tmp-12345"));
}

TEST_CASE("hostile: verify compares against the whole golden set") {
  TempTree dir("hostile-verify");
  const fs::path golden = dir.path() / "golden";
  fs::copy(VSSGA_GOLDEN_DIR, golden, fs::copy_options::recursive);
  SUBCASE("the full set passes") {
    const RunResult r = vssga::test::run_vssga({"verify", "--golden", golden.string()});
    CHECK_MESSAGE(r.status == 0, r.err);
  }
  SUBCASE("one case's expected files deleted") {
    fs::remove_all(golden / "small" / "expected" / "case3");
    const RunResult r = vssga::test::run_vssga({"verify", "--golden", golden.string()});
    CHECK(r.status == 1);
    CHECK(r.out.find("case3/best.json (written by the run, missing from") != std::string::npos);
  }
  SUBCASE("every expected file deleted") {
    fs::remove_all(golden / "small" / "expected");
    fs::create_directories(golden / "small" / "expected");
    const RunResult r = vssga::test::run_vssga({"verify", "--golden", golden.string()});
    CHECK(r.status == 1);
  }
}

TEST_CASE("hostile: verify reads its golden set without following links, naming what it refuses") {
  TempTree dir("hostile-verify-links");
  const fs::path golden = dir.path() / "golden";
  fs::copy(VSSGA_GOLDEN_DIR, golden, fs::copy_options::recursive);
  const fs::path expected = golden / "small" / "expected" / "case1";
  const auto refused = [&](const fs::path& path, const std::string& kind) {
    const RunResult r = vssga::test::run_vssga({"verify", "--golden", golden.string()});
    CHECK(r.status == 2);
    CHECK(r.err == fmt::format("vssga: error: --golden: expected a golden set of directories and "
                               "regular files (no links), found \"{}\" ({})\n",
                               path.string(), kind));
    CHECK(r.out.empty());
  };
  SUBCASE("a link to /etc/passwd among the expected files") {
    fs::create_symlink("/etc/passwd", expected / "passwd");
    refused(expected / "passwd", "a symbolic link");
  }
  SUBCASE("an expected file replaced by a link to the real one") {
    fs::rename(expected / "best.json", dir.path() / "best.json");
    fs::create_symlink(dir.path() / "best.json", expected / "best.json");
    refused(expected / "best.json", "a symbolic link");
  }
  SUBCASE("a golden run that is a link to a directory") {
    fs::create_directory_symlink(golden / "small", golden / "linked");
    refused(golden / "linked", "a symbolic link");
  }
  SUBCASE("a dangling link") {
    fs::create_symlink(dir.path() / "nothing", golden / "small" / "dangling");
    refused(golden / "small" / "dangling", "a symbolic link");
  }
  SUBCASE("a FIFO") {
    REQUIRE(::mkfifo((expected / "fifo").c_str(), 0600) == 0);
    refused(expected / "fifo", "a FIFO");
  }
}

TEST_CASE("hostile: a path too long for the file system keeps its cause in the message") {
  TempTree dir("hostile-long-path");
  const std::string name = (dir.path() / std::string(300, 'x')).string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", "--case", "1", "--out", name},
        std::vector<std::string>{"tune", "--config", name, "--print-config"}}) {
    const RunResult r = vssga::test::run_vssga(args);
    CAPTURE(args[0]);
    CHECK(r.status == 2);
    CHECK(r.err.find("(File name too long)") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}
