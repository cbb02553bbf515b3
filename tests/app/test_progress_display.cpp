// The status line of vssga tune: rewritten in place on a terminal, silent when quiet; a log
// line from any thread ends it first.
#include <doctest/doctest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vssga/app/tune/progress_display.hpp"
#include "vssga/app/tune/status_line.hpp"

using vssga::app::ProgressDisplay;
using vssga::app::ProgressSample;

namespace {

std::string contents(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text += static_cast<char>(c);
  return text;
}

ProgressSample sample(int generation) {
  ProgressSample s;
  s.case_number = 2;
  s.generation = generation;
  s.generations = 200;
  s.best_ev = 0.25;
  s.evaluations_per_s = 123.4;
  s.case_eta_s = 75;
  s.job_eta_s = 200;
  return s;
}

/// A baseline's sample: evaluations so far of a budget of `budget`, 6 generations.
ProgressSample baseline_sample(int case_number, std::size_t evaluations, std::size_t budget) {
  ProgressSample s = sample(0);
  s.case_number = case_number;
  s.generations = 6;
  s.evaluations = evaluations;
  s.evaluation_budget = budget;
  return s;
}

/// The log lines (Lines mode goes through spdlog) that `feed` makes a Lines display print.
template <typename Feed>
std::vector<std::string> logged_lines(Feed feed) {
  std::ostringstream out;
  const auto previous = spdlog::default_logger();
  auto logger = std::make_shared<spdlog::logger>(
      "progress-test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  logger->set_pattern("%v");
  spdlog::set_default_logger(logger);
  {
    ProgressDisplay display(stderr, ProgressDisplay::Mode::Lines);
    feed(display);
  }
  spdlog::set_default_logger(previous);
  std::vector<std::string> lines;
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

TEST_CASE("progress display: the status line names case, generation, Ev, VSS state, rate, ETAs") {
  CHECK(ProgressDisplay::status_text(sample(7)) ==
        "case 2 | gen    7/200 | best Ev 0.250000 | normal   |   123.4 eval/s | ETA 1m15s (job "
        "3m20s)");
  ProgressSample outside = sample(7);
  outside.job_eta_s = outside.case_eta_s;  // the last case: no job ETA beside it
  outside.gains_outside = 3;
  CHECK(ProgressDisplay::status_text(outside) ==
        "case 2 | gen    7/200 | best Ev 0.250000 | normal   |   123.4 eval/s | ETA 1m15s | 3 "
        "gains outside the original space");
}

TEST_CASE(
    "progress display: live mode rewrites one line in place and ends it with the final line") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  {
    ProgressDisplay display(file, ProgressDisplay::Mode::Live);
    display.update(sample(1));
    display.update(sample(2));
    display.finish_case("case 2: best Ev 0.25");
  }
  CHECK(contents(file) == "\r\x1b[K" + ProgressDisplay::status_text(sample(1)) + "\r\x1b[K" +
                              ProgressDisplay::status_text(sample(2)) +
                              "\r\x1b[Kcase 2: best Ev 0.25\n");
  std::fclose(file);
}

TEST_CASE("progress display: an open live line is ended before the display goes; quiet is silent") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  { ProgressDisplay(file, ProgressDisplay::Mode::Live).update(sample(1)); }
  CHECK(contents(file).back() == '\n');
  std::FILE* quiet_file = std::tmpfile();
  REQUIRE(quiet_file != nullptr);
  {
    ProgressDisplay quiet(quiet_file, true);
    CHECK(quiet.mode() == ProgressDisplay::Mode::Silent);
    quiet.update(sample(1));
    quiet.finish_case("done");
  }
  CHECK(contents(quiet_file).empty());
  std::fclose(file);
  std::fclose(quiet_file);
}

TEST_CASE(
    "progress display: a baseline's line counts evaluations against the budget, its ETAs come "
    "from evaluations") {
  ProgressSample s = baseline_sample(2, 1234, 20100);
  s.evaluations_per_s = 123.4;
  s.case_eta_s = 75;
  s.job_eta_s = 200;
  CHECK(ProgressDisplay::status_text(s) ==
        "case 2 | eval  1234/20100 | best Ev 0.250000 |   123.4 eval/s | ETA 1m15s (job 3m20s)");

  // 100 evaluations in 50 s this session; 300 of 1000 done; two cases after this one.
  ProgressSample e = baseline_sample(2, 300, 1000);
  vssga::app::estimate_from_evaluations(e, 100, 50.0, 2);
  CHECK(e.evaluations_per_s == 2.0);
  CHECK(e.case_eta_s == 350.0);                         // 700 left at 0.5 s each
  CHECK(e.job_eta_s == 350.0 + 1000.0);                 // and 2000 more
  vssga::app::estimate_from_evaluations(e, 0, 0.0, 2);  // nothing timed yet
  CHECK(e.evaluations_per_s == 0.0);
  CHECK(e.case_eta_s == 0.0);
}

TEST_CASE(
    "progress display: without a terminal a baseline prints one line per generation's worth of "
    "evaluations and the one that reaches the budget; the VSS-GA one per generation") {
  // sea: population 10, 6 generations (budget 70): generation 0 then 60 one-offspring ones.
  const std::vector<std::string> sea = logged_lines([](ProgressDisplay& display) {
    for (std::size_t evaluations = 10; evaluations <= 70; ++evaluations)
      display.update(baseline_sample(1, evaluations, 70));
    display.update(baseline_sample(3, 10, 70));  // the next case starts its own count
  });
  REQUIRE(sea.size() == 8);
  for (std::size_t i = 0; i < 7; ++i) {
    INFO("line " << i << ": " << sea[i]);
    CHECK(sea[i].find(fmt::format("case 1 | eval {}/70 |", 10 * (i + 1))) == 0);
  }
  CHECK(sea[7].find("case 3 | eval 10/70 |") == 0);

  // A generation of the population's size is always a line; so is a resumed case's first.
  const std::vector<std::string> pso = logged_lines([](ProgressDisplay& display) {
    for (std::size_t evaluations = 40; evaluations <= 70; evaluations += 10)
      display.update(baseline_sample(1, evaluations, 70));
  });
  CHECK(pso.size() == 4);
  // Uneven steps: a line once 10 evaluations have run since the last, and the budget's line.
  const std::vector<std::string> uneven = logged_lines([](ProgressDisplay& display) {
    for (const std::size_t evaluations : {10, 15, 21, 25, 31, 35, 39, 45, 49, 55, 59, 65, 69, 70})
      display.update(baseline_sample(1, evaluations, 70));
  });
  std::vector<std::string> expected;
  for (const std::size_t evaluations : {10, 21, 31, 45, 55, 65, 70})
    expected.push_back(ProgressDisplay::status_text(baseline_sample(1, evaluations, 70)));
  CHECK(uneven == expected);

  const std::vector<std::string> ga = logged_lines([](ProgressDisplay& display) {
    for (int g = 0; g <= 6; ++g) display.update(sample(g));
  });
  REQUIRE(ga.size() == 7);
  CHECK(ga[3] == ProgressDisplay::status_text(sample(3)));
}

TEST_CASE(
    "progress display: on a terminal a baseline's live line is rewritten once a generation's "
    "worth of evaluations has run, not after every pagmo generation") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  {
    // sea: population 10, budget 70, one offspring a generation after generation 0.
    ProgressDisplay display(file, ProgressDisplay::Mode::Live);
    for (std::size_t evaluations = 10; evaluations <= 70; ++evaluations)
      display.update(baseline_sample(1, evaluations, 70));
    display.finish_case("case 1: done");
  }
  std::string expected;
  for (std::size_t evaluations = 10; evaluations <= 70; evaluations += 10)
    expected += "\r\x1b[K" + ProgressDisplay::status_text(baseline_sample(1, evaluations, 70));
  CHECK(contents(file) == expected + "\r\x1b[Kcase 1: done\n");
  std::fclose(file);
}

namespace {

/// Installs the line-aware logger on `file` (pattern "%l: %v") and restores the previous
/// default logger when it goes.
class LoggerOn {
 public:
  explicit LoggerOn(std::FILE* file) : previous_(spdlog::default_logger()) {
    vssga::app::install_line_aware_logger("status-line-test", file);
    spdlog::set_pattern("%l: %v");
  }
  ~LoggerOn() { spdlog::set_default_logger(previous_); }
  LoggerOn(const LoggerOn&) = delete;
  LoggerOn& operator=(const LoggerOn&) = delete;

 private:
  std::shared_ptr<spdlog::logger> previous_;
};

}  // namespace

// The terminal's status line and the line-aware logger (status_line.hpp): a message logged
// while the live line is open, from any thread, starts on its own line; the status line is
// drawn again after it.

TEST_CASE("status line: status_line_open follows the line (the signal handler reads it)") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  CHECK_FALSE(vssga::app::status_line_open());
  vssga::app::show_status_line(file, "working");
  CHECK(vssga::app::status_line_open());
  vssga::app::end_status_line();
  CHECK_FALSE(vssga::app::status_line_open());
  vssga::app::show_status_line(file, "working");
  vssga::app::finish_status_line(file, "done");
  CHECK_FALSE(vssga::app::status_line_open());
  CHECK(contents(file) == "\r\x1b[Kworking\n\r\x1b[Kworking\r\x1b[Kdone\n");
  std::fclose(file);
}

TEST_CASE("status line: an error logged by another thread ends the open live line first") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  {
    const LoggerOn logger(file);
    ProgressDisplay display(file, ProgressDisplay::Mode::Live);
    display.update(sample(1));
    std::thread worker([] { spdlog::error("case 1: an evaluation failed"); });
    worker.join();
    display.update(sample(2));
    display.finish_case("case 1: done");
  }
  CHECK(contents(file) == "\r\x1b[K" + ProgressDisplay::status_text(sample(1)) +
                              "\nerror: case 1: an evaluation failed\n\r\x1b[K" +
                              ProgressDisplay::status_text(sample(2)) + "\r\x1b[Kcase 1: done\n");
  std::fclose(file);
}

TEST_CASE(
    "status line: with no line open a log line adds no line end; a closed line stays closed") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  {
    const LoggerOn logger(file);
    spdlog::warn("first");
    {
      ProgressDisplay display(file, ProgressDisplay::Mode::Live);
      display.update(sample(1));
      display.finish_case("case 1: done");
    }
    spdlog::warn("second");
    vssga::app::end_status_line();  // nothing open: nothing written
  }
  CHECK(contents(file) == "warning: first\n\r\x1b[K" + ProgressDisplay::status_text(sample(1)) +
                              "\r\x1b[Kcase 1: done\nwarning: second\n");
  std::fclose(file);
}

TEST_CASE(
    "status line: the destructor of a live display that a log line already ended adds no blank "
    "line") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  {
    const LoggerOn logger(file);
    ProgressDisplay display(file, ProgressDisplay::Mode::Live);
    display.update(sample(3));
    spdlog::info("stopping");
  }
  CHECK(contents(file) ==
        "\r\x1b[K" + ProgressDisplay::status_text(sample(3)) + "\ninfo: stopping\n");
  std::fclose(file);
}
