#pragma once
/// What a person sees while `vssga tune` runs. On a terminal: one status line per case that is
/// rewritten in place after every generation (case, generation/total, best Ev, VSS state,
/// evaluations/s, ETA of the case and of the whole job) and stays as the case's final line.
/// Anywhere else (CI, a pipe, a log file): one log line per generation, as plain text.
/// No Debian package does this for C++; a line of fmt and two escape sequences suffice.

#include <cstdio>
#include <string>

#include "vssga/ga/stagnation_monitor.hpp"

namespace vssga::app {

/// One generation's progress, as the display shows it.
struct ProgressSample {
  int case_number = 0;
  int generation = 0, generations = 0;
  double best_ev = 0;
  ga::VssState vss_state = ga::VssState::Normal;
  /// Gains of the best-so-far individual outside the original search space (0 when confined).
  int gains_outside = 0;
  double evaluations_per_s = 0;
  double case_eta_s = 0, job_eta_s = 0;
};

class ProgressDisplay {
 public:
  enum class Mode { Live, Lines, Silent };

  /// Live when `stream` is a terminal, Lines otherwise; Silent when `quiet`.
  ProgressDisplay(std::FILE* stream, bool quiet);
  explicit ProgressDisplay(std::FILE* stream, Mode mode) : stream_(stream), mode_(mode) {}
  /// Ends a live line still open (an exception, a stop), so the shell prompt starts clean.
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  [[nodiscard]] Mode mode() const { return mode_; }

  /// After every generation.
  void update(const ProgressSample& sample);
  /// The case's final line (live: replaces the status line and ends it).
  void finish_case(const std::string& final_line);
  /// Any other message while a live line is open (a warning): printed on its own line.
  void message(const std::string& line);

  /// Ends a live status line still open, so that a log line (a warning) starts on its own.
  void close_line();

  /// The text of one status line (without escape sequences or line end).
  [[nodiscard]] static std::string status_text(const ProgressSample& sample);

 private:
  std::FILE* stream_;
  Mode mode_;
  bool line_open_ = false;
};

}  // namespace vssga::app
