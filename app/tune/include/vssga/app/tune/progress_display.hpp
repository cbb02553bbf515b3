#pragma once
/// What a person sees while `vssga tune` runs. On a terminal: one status line per case that is
/// rewritten in place after every generation (case, generation/total, best Ev, VSS state,
/// evaluations/s, ETA of the case and of the whole job) and stays as the case's final line.
/// Anywhere else (CI, a pipe, a log file): one log line per generation, as plain text.
/// The live line is drawn through status_line.hpp, so that a message logged meanwhile (from
/// any thread, through the line-aware logger) starts on its own line.
/// A pagmo baseline counts evaluations instead of generations (docs/BASELINES.md): its
/// generations may cost one evaluation each (sea), so "generation g/G" would say nothing of
/// the work done or left; its line (live or logged) is shown once per population's worth of
/// evaluations.
/// No Debian package does this for C++; a line of fmt and two escape sequences suffice.

#include <cstddef>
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
  /// A baseline's line counts these instead of generations: evaluations so far of the case's
  /// budget (evaluation_budget). Both 0 for the VSS-GA, whose line counts generations.
  std::size_t evaluations = 0, evaluation_budget = 0;
};

/// A baseline's rate and ETAs, from this session's evaluations (a resumed case has no earlier
/// timings): `session_evaluations` run in `session_s` seconds; the case's and the job's ETA
/// from the evaluations left of sample.evaluation_budget, and of a whole budget for each of
/// the `cases_after` cases still to come. Sets evaluations_per_s, case_eta_s and job_eta_s.
void estimate_from_evaluations(ProgressSample& sample, std::size_t session_evaluations,
                               double session_s, std::size_t cases_after);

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

  /// After every generation. A baseline's generation is shown (a log line, or the live line
  /// rewritten) only once a generation's worth of evaluations (evaluation_budget /
  /// (generations + 1), the population) has run since the case's last one, or when it reaches
  /// the budget: about as often as the VSS-GA's, where sea would show one per offspring.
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
  /// For a baseline: whether this sample is shown (see update).
  [[nodiscard]] bool line_due(const ProgressSample& sample) const;

  std::FILE* stream_;
  Mode mode_;
  /// The case and evaluations of the last baseline sample shown.
  int line_case_ = 0;
  std::size_t line_evaluations_ = 0;
};

}  // namespace vssga::app
