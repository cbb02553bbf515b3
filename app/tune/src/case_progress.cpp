#include "vssga/app/tune/case_progress.hpp"

#include <algorithm>

namespace vssga::app {

CaseProgress::CaseProgress(const TuneConfig& config, const ga::SearchSpace& original,
                           int case_number, std::size_t cases_after, ProgressDisplay& display)
    : config_(config),
      original_(original),
      case_number_(case_number),
      cases_after_(cases_after),
      display_(display),
      unit_(work_unit(config)) {}

void CaseProgress::record(const ga::GenerationRecord& r) {
  elapsed_s_ += r.wall_time_s;
  ++generations_timed_;
  ProgressSample sample;
  sample.case_number = case_number_;
  sample.generation = r.generation;
  sample.generations = static_cast<int>(config_.ga.generations);
  sample.best_ev = r.best_cost;
  sample.vss_state = r.vss_state;
  sample.gains_outside = static_cast<int>(original_.count_outside(r.best_x));
  if (unit_ == WorkUnit::Evaluation) {
    evaluations_done_ += r.evaluations;
    session_evaluations_ += r.evaluations;
    sample.evaluations = evaluations_done_;
    sample.evaluation_budget = evaluation_budget(config_);
    estimate_from_evaluations(sample, session_evaluations_, elapsed_s_, cases_after_);
    display_.update(sample);
    return;
  }
  sample.evaluations_per_s =
      r.wall_time_s > 0 ? static_cast<double>(r.evaluations) / r.wall_time_s : 0;
  const double per_generation = elapsed_s_ / generations_timed_;
  sample.case_eta_s = std::max(0.0, (config_.ga.generations - r.generation) * per_generation);
  sample.job_eta_s = sample.case_eta_s + static_cast<double>(cases_after_) *
                                             (config_.ga.generations + 1) * per_generation;
  display_.update(sample);
}

}  // namespace vssga::app
