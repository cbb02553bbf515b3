// The terminal's status line and the line-aware logger: a message logged while tune's live line
// is open, from any thread, starts on its own line; the status line is drawn again after it.
#include <doctest/doctest.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <string>
#include <thread>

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
  s.case_number = 1;
  s.generation = generation;
  s.generations = 10;
  s.best_ev = 0.5;
  return s;
}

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
