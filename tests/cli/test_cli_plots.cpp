// The external program (gnuplot) as a hostile world sees it: output paths of any bytes never
// reach its interpreter, a failing, truncating or never-ending gnuplot costs a warning on
// stderr and nothing else, a stop request kills it at once, and its own chatter never reaches
// stdout (or stderr, on --quiet).
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_driver.hpp"
#include "tiny_sweep.hpp"

namespace {

using namespace vssga;
namespace fs = std::filesystem;
using std::chrono::milliseconds;

/// A stand-in `gnuplot` (a shell script) in dir/name/, first on PATH in the returned options.
test::RunOptions with_fake_gnuplot(const test::TempTree& dir, const std::string& name,
                                   const std::string& body,
                                   std::vector<std::string> environment = {}) {
  const fs::path bin = dir.path() / name;
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\n" << body;
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const char* path = std::getenv("PATH");
  environment.push_back(fmt::format("PATH={}:{}", bin.string(), path != nullptr ? path : ""));
  test::RunOptions options;
  options.environment = std::move(environment);
  return options;
}

bool have_gnuplot() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
    if (::access((dirs.substr(start, colon - start) + "/gnuplot").c_str(), X_OK) == 0) return true;
    start = colon + 1;
  }
  return false;
}

/// Output directory names a shell or gnuplot would read as code, each trying to create
/// `marker`: newlines (gnuplot's `!` shell escape on a line of its own), quotes, backquotes
/// (gnuplot substitutes them even inside quotes), $(...), backslashes, '@' macros, controls.
std::vector<std::string> hostile_names(const fs::path& marker) {
  const std::string m = marker.string();
  return {"nl\n!touch " + m + "\nx",
          "q'\n!touch " + m + "\n'",
          "bt`touch " + m + "`",
          "dollar$(touch " + m + ")",
          "dq\"\\\"\n!touch " + m,
          "bang !touch " + m,
          "back\\slash\\n\\",
          "at@foo %s ;",
          "ctl\r\t\x1b x"};
}

/// Every regular file under `dir` named `name`, at any depth (a hostile output directory may
/// itself be called so).
std::vector<fs::path> find_named(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() == name) found.push_back(entry.path());
  }
  return found;
}

std::string tune_config(const test::TempTree& dir) {
  return dir.write("c.toml", test::tiny_tune_config(8, 2)).string();
}

/// Writes a minimal "image" with the end marker of its kind to the output the script names,
/// chatters on stdout and stderr, and exits 0: a gnuplot that works but talks.
const char* const kTalkativeGnuplot =
    "out=$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\")\n"
    "echo 'gnuplot chatter on stdout'; echo 'gnuplot warning: on stderr' >&2\n"
    "case \"$out\" in *.png.vssga-tmp-*) printf 'PNG\\000\\000\\000\\000IEND\\256\\102\\140\\202' "
    "> \"$out\";; *) printf '<svg></svg>\\n' > \"$out\";; esac\n";

}  // namespace

TEST_CASE("plots: hostile --out paths never reach gnuplot's interpreter (real gnuplot)") {
  if (!have_gnuplot()) {
    MESSAGE("skipped: no gnuplot on PATH");
    return;
  }
  test::TempTree dir("plots-hostile");
  const fs::path marker = dir.path() / "PWNED";
  const std::vector<std::string> names = hostile_names(marker);
  for (const std::string& name : names) {
    INFO("simulate --out " << name);
    const fs::path out = dir.path() / "sim" / name;
    const test::RunResult r =
        test::run_vssga({"simulate", "--case", "1", "--json", "--out", out.string()});
    CHECK_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
    CHECK(r.err.empty());
    CHECK(nlohmann::json::accept(r.out));
    for (const char* file : {"trajectory.csv", "path.png", "path.svg", "error.png", "error.svg"})
      CHECK(fs::exists(out / file));
    CHECK(test::incomplete_files(out).empty());
  }
  // One name holding every hostile kind, through every command that plots.
  std::string all = "all";
  for (const std::string& name : names) all += name.substr(0, name.find('/')) + "_";
  all += "\n!touch " + marker.string() + "\n";
  const fs::path tune_out = dir.path() / "tune" / all;
  const test::RunResult tune = test::run_vssga(
      {"tune", "--config", tune_config(dir), "--out", tune_out.string(), "--quiet"});
  CHECK_MESSAGE(tune.status == 0, tune.describe() << ": " << tune.err);
  CHECK(tune.err.empty());
  for (const char* file : {"convergence.png", "gains.svg", "best_path.png", "best_error.svg"})
    CHECK(fs::exists(tune_out / "case1" / file));
  CHECK(test::incomplete_files(tune_out).empty());

  const fs::path spec = dir.write("sweep.toml", test::tiny_sweep_toml(2));
  const fs::path sweep_out = dir.path() / "sweep" / all;
  const test::RunResult sweep =
      test::run_vssga({"sweep", "--config", spec.string(), "--out", sweep_out.string(), "--quiet"});
  CHECK_MESSAGE(sweep.status == 0, sweep.describe() << ": " << sweep.err);
  CHECK(test::incomplete_files(sweep_out).empty());  // before the report: it knows no .dat
  const test::RunResult report = test::run_vssga({"report", sweep_out.string(), "--quiet"});
  CHECK_MESSAGE(report.status == 0, report.describe() << ": " << report.err);
  CHECK(report.err.empty());
  bool report_plots = false;
  for (const auto& entry : fs::directory_iterator(sweep_out / "plots"))
    report_plots = report_plots || entry.path().extension() == ".png";
  CHECK(report_plots);

  CHECK_FALSE(fs::exists(marker));
  CHECK(find_named(dir.path(), "PWNED").empty());
}

TEST_CASE("plots: gnuplot's scripts never hold a path of the user's (every command)") {
  // A recording gnuplot: whatever script vssga feeds it is appended to a log. The scripts name
  // files only by vssga's own relative names, so no byte of the output path is in them.
  test::TempTree dir("plots-scripts");
  const fs::path log = dir.path() / "scripts.log";
  const test::RunOptions options =
      with_fake_gnuplot(dir, "bin", "cat >> \"$VSSGA_TEST_GNUPLOT_LOG\"\nexit 1\n",
                        {"VSSGA_TEST_GNUPLOT_LOG=" + log.string()});
  const fs::path marker = dir.path() / "PWNED";
  const std::string name = "x'`\"$(touch " + marker.string() + ")\n!touch " + marker.string();
  const fs::path sim_out = dir.path() / "sim" / name;
  CHECK(test::run_vssga({"simulate", "--case", "1", "--out", sim_out.string()}, options).status ==
        0);
  const fs::path tune_out = dir.path() / "tune" / name;
  CHECK(test::run_vssga(
            {"tune", "--config", tune_config(dir), "--out", tune_out.string(), "--quiet"}, options)
            .status == 0);
  const fs::path spec = dir.write("sweep.toml", test::tiny_sweep_toml(2));
  const fs::path sweep_out = dir.path() / "sweep" / name;
  CHECK(test::run_vssga(
            {"sweep", "--config", spec.string(), "--out", sweep_out.string(), "--quiet"}, options)
            .status == 0);
  CHECK(test::run_vssga({"report", sweep_out.string(), "--quiet"}, options).status == 0);
  const std::string scripts = test::read_file(log);
  CHECK(scripts.find("set output '.best_path.png.vssga-tmp-") != std::string::npos);
  CHECK(scripts.find("_distributions.dat'") != std::string::npos);
  CHECK(scripts.find(dir.path().string()) == std::string::npos);
  CHECK(scripts.find('`') == std::string::npos);
  CHECK_FALSE(fs::exists(marker));
}

TEST_CASE("plots: a failing gnuplot is a warning on stderr naming the plot, stdout stays data") {
  test::TempTree dir("plots-failing");
  const test::RunOptions options = with_fake_gnuplot(
      dir, "bin", "echo 'gnuplot chatter on stdout'\necho 'gnuplot: error' >&2\nexit 1\n");
  const fs::path out = dir.path() / "sim";
  const test::RunResult r =
      test::run_vssga({"simulate", "--case", "1", "--json", "--out", out.string()}, options);
  CHECK_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  CHECK(nlohmann::json::accept(r.out));  // pure JSON, nothing before or after
  CHECK(r.out.find("chatter") == std::string::npos);
  CHECK(r.err.find(fmt::format("plot {} not rendered: gnuplot exited with status 1",
                               (out / "path.png").string())) != std::string::npos);
  CHECK(r.err.find((out / "error.png").string()) != std::string::npos);
  CHECK(test::files_in(out) == std::vector<std::string>{"trajectory.csv"});  // no image, no temp

  const test::RunResult text =
      test::run_vssga({"simulate", "--case", "1", "--out", out.string()}, options);
  CHECK(text.status == 0);
  CHECK(text.out.find("plots not rendered") != std::string::npos);  // no false "and plots"
}

TEST_CASE("plots: an image gnuplot leaves incomplete (full disk) is never renamed into place") {
  // A gnuplot that writes a few bytes and exits 0, as it does on a full disk: the image has no
  // end marker, so it stays absent, with a warning; the run's other files are all there.
  test::TempTree dir("plots-truncated");
  const test::RunOptions options = with_fake_gnuplot(
      dir, "bin", "out=$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\")\nprintf partial > \"$out\"\n");
  const fs::path out = dir.path() / "run";
  const test::RunResult r = test::run_vssga(
      {"tune", "--config", tune_config(dir), "--out", out.string(), "--quiet"}, options);
  CHECK_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  CHECK(r.err.find(fmt::format("plot {} not rendered: its image is incomplete",
                               (out / "case1" / "convergence.png").string())) != std::string::npos);
  CHECK(fs::exists(out / "case1" / "best.json"));
  CHECK(fs::exists(out / "summary.md"));
  for (const std::string& f : test::files_in(out)) {
    INFO(f);
    CHECK(f.find(".png") == std::string::npos);
    CHECK(f.find(".svg") == std::string::npos);
  }
  CHECK(test::incomplete_files(out).empty());
}

TEST_CASE("plots: gnuplot's own messages never show, --quiet prints nothing when plots render") {
  test::TempTree dir("plots-quiet");
  const test::RunOptions options = with_fake_gnuplot(dir, "bin", kTalkativeGnuplot);
  const fs::path out = dir.path() / "run";
  const test::RunResult r = test::run_vssga(
      {"tune", "--config", tune_config(dir), "--out", out.string(), "--quiet"}, options);
  CHECK_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  CHECK(r.out.empty());
  CHECK(r.err.empty());
  CHECK(fs::exists(out / "case1" / "convergence.png"));
  CHECK(fs::exists(out / "case1" / "best_error.svg"));
  const fs::path sim = dir.path() / "sim";
  const test::RunResult json =
      test::run_vssga({"simulate", "--case", "1", "--json", "--out", sim.string()}, options);
  CHECK(json.status == 0);
  CHECK(json.err.empty());
  CHECK(nlohmann::json::accept(json.out));
}

TEST_CASE("plots: a gnuplot that never exits is killed at its time limit, with its children") {
  test::TempTree dir("plots-hang");
  const fs::path pids = dir.path() / "pids";
  const test::RunOptions options = with_fake_gnuplot(
      dir, "bin", fmt::format("sleep 1000 &\necho $! >> '{}'\nwait\n", pids.string()),
      {"VSSGA_GNUPLOT_TIMEOUT_S=1"});
  const fs::path out = dir.path() / "sim";
  const test::RunResult r =
      test::run_vssga({"simulate", "--case", "1", "--json", "--out", out.string()}, options);
  CHECK_MESSAGE(r.status == 0, r.describe() << ": " << r.err);
  CHECK(r.seconds < 30);
  CHECK(nlohmann::json::accept(r.out));
  CHECK(r.err.find("gnuplot ran past its time limit of 1 s and was killed") != std::string::npos);
  CHECK(test::files_in(out) == std::vector<std::string>{"trajectory.csv"});
  // The sleep gnuplot started went with it (its process group was killed).
  std::ifstream in(pids);
  int count = 0;
  for (pid_t pid; in >> pid; ++count) {
    INFO("pid " << pid);
    bool gone = false;
    for (int i = 0; i < 200 && !gone; ++i) {
      std::ifstream stat(fmt::format("/proc/{}/stat", pid));
      std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
      gone = text.empty() || text.find(") Z") != std::string::npos;
      if (!gone) std::this_thread::sleep_for(milliseconds(10));
    }
    CHECK(gone);
  }
  CHECK(count >= 1);
}

TEST_CASE("plots: one SIGTERM while gnuplot hangs stops tune at once, a resume finishes the case") {
  test::TempTree dir("plots-stop");
  const fs::path started = dir.path() / "started";
  const test::RunOptions hanging = with_fake_gnuplot(
      dir, "hang", fmt::format("touch '{}'\nexec sleep 1000\n", started.string()));
  const fs::path out = dir.path() / "run";
  const std::string config = tune_config(dir);
  test::Process tune({"tune", "--config", config, "--out", out.string(), "--quiet"}, hanging);
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(60'000);
  while (!fs::exists(started) && tune.running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(milliseconds(5));
  REQUIRE(fs::exists(started));
  const auto signalled = std::chrono::steady_clock::now();
  tune.send(SIGTERM);
  const test::RunResult r = tune.wait();
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  CHECK_MESSAGE(r.status == 130, r.describe() << ": " << r.err);
  CHECK(stop_s < 10);  // not 60 s per plot: gnuplot killed at once
  CHECK(r.err.find("second interrupt") == std::string::npos);
  CHECK_FALSE(fs::exists(out / "case1" / "best.json"));
  CHECK(fs::exists(out / "case1" / "checkpoint.vck"));
  CHECK(test::incomplete_files(out).empty());

  const test::RunResult resumed =
      test::run_vssga({"tune", "--resume", out.string(), "--quiet"},
                      with_fake_gnuplot(dir, "talk", kTalkativeGnuplot));
  CHECK_MESSAGE(resumed.status == 0, resumed.describe() << ": " << resumed.err);
  CHECK(fs::exists(out / "case1" / "best.json"));
  CHECK(fs::exists(out / "case1" / "convergence.png"));
  CHECK_FALSE(fs::exists(out / "case1" / "checkpoint.vck"));
}
