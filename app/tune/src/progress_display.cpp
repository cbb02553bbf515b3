#include "vssga/app/tune/progress_display.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "vssga/app/io/duration.hpp"

namespace vssga::app {

ProgressDisplay::ProgressDisplay(std::FILE* stream, bool quiet)
    : stream_(stream),
      mode_(quiet                        ? Mode::Silent
            : ::isatty(::fileno(stream)) ? Mode::Live
                                         : Mode::Lines) {}

ProgressDisplay::~ProgressDisplay() {
  close_line();
}

std::string ProgressDisplay::status_text(const ProgressSample& s) {
  std::string text =
      fmt::format("case {} | gen {:>4}/{} | best Ev {:.6f} | {:<8} | {:7.1f} eval/s | ETA {}",
                  s.case_number, s.generation, s.generations, s.best_ev, ga::to_string(s.vss_state),
                  s.evaluations_per_s, format_duration(s.case_eta_s));
  if (s.job_eta_s > s.case_eta_s) text += fmt::format(" (job {})", format_duration(s.job_eta_s));
  if (s.gains_outside > 0) {
    text += fmt::format(" | {} gain{} outside the original space", s.gains_outside,
                        s.gains_outside == 1 ? "" : "s");
  }
  return text;
}

void ProgressDisplay::update(const ProgressSample& sample) {
  switch (mode_) {
    case Mode::Silent:
      return;
    case Mode::Lines:
      spdlog::info("{}", status_text(sample));
      return;
    case Mode::Live:
      // Carriage return and "erase to end of line": the status line is rewritten in place.
      fmt::print(stream_, "\r\x1b[K{}", status_text(sample));
      std::fflush(stream_);
      line_open_ = true;
      return;
  }
}

void ProgressDisplay::finish_case(const std::string& final_line) {
  switch (mode_) {
    case Mode::Silent:
      return;
    case Mode::Lines:
      spdlog::info("{}", final_line);
      return;
    case Mode::Live:
      fmt::print(stream_, "\r\x1b[K{}\n", final_line);
      std::fflush(stream_);
      line_open_ = false;
      return;
  }
}

void ProgressDisplay::message(const std::string& line) {
  close_line();
  if (mode_ != Mode::Silent) spdlog::info("{}", line);
}

void ProgressDisplay::close_line() {
  if (line_open_) {
    std::fputc('\n', stream_);
    std::fflush(stream_);
    line_open_ = false;
  }
}

}  // namespace vssga::app
