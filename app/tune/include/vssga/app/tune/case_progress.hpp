#pragma once
/// The progress samples of one case, from its generation records: what the display shows
/// while a case runs (progress_display.hpp), with the rate and the ETAs of the case and of the
/// job estimated from this session's timings (a resumed case has none of earlier sessions).

#include <cstddef>

#include "vssga/app/tune/algorithm_choice.hpp"
#include "vssga/app/tune/progress_display.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/ga/ga_state.hpp"

namespace vssga::app {

class CaseProgress {
 public:
  /// Case `case_number` of `config`, `cases_after` cases of the run still to come after it;
  /// `original` is the configured search space (the best's gains outside it are shown).
  /// Keeps references to all but the numbers.
  CaseProgress(const TuneConfig& config, const ga::SearchSpace& original, int case_number,
               std::size_t cases_after, ProgressDisplay& display);

  /// A case resumed from a checkpoint after `evaluations` evaluations: a baseline's line counts
  /// from there.
  void resumed(std::size_t evaluations) { evaluations_done_ = evaluations; }
  /// The observer of the case's generations: shows the sample of `record`. The VSS-GA's count
  /// generations; a baseline's count evaluations against its budget (WorkUnit).
  void record(const ga::GenerationRecord& record);

 private:
  const TuneConfig& config_;
  const ga::SearchSpace& original_;
  int case_number_;
  std::size_t cases_after_;
  ProgressDisplay& display_;
  WorkUnit unit_;
  double elapsed_s_ = 0;
  int generations_timed_ = 0;
  /// Evaluations so far in the case, and in this session.
  std::size_t evaluations_done_ = 0, session_evaluations_ = 0;
};

}  // namespace vssga::app
