#pragma once
/// The VSS-GA as a TuningCase: ga::GeneticAlgorithm stepping its own GaState.

#include <optional>

#include "vssga/app/tune/tuning_case.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/evaluation_problem.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

namespace vssga::app {

class GaCase final : public TuningCase {
 public:
  /// Without `resume`, builds and evaluates generation 0 (not reported to an observer: the
  /// VSS-GA's progress starts at generation 1); otherwise continues that state (a
  /// checkpoint's), which must fit `config` (std::invalid_argument naming what does not, from
  /// ga::GeneticAlgorithm::check_compatible). `problem` and `evaluator` must outlive the case.
  GaCase(ga::GaConfig config, const core::EvaluationProblem& problem,
         core::BatchEvaluator& evaluator, std::optional<ga::GaState> resume);

  [[nodiscard]] const ga::GaState& state() const override { return state_; }
  [[nodiscard]] std::string saved_state() const override { return {}; }
  [[nodiscard]] bool finished() const override { return algorithm_.finished(state_); }
  void step(const Observer& observer) override { algorithm_.step(state_, observer); }
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> info() const override {
    return {};
  }

 private:
  ga::GeneticAlgorithm algorithm_;
  ga::GaState state_;
};

}  // namespace vssga::app
