#include "vssga/app/tune/ga_case.hpp"

#include <utility>

namespace vssga::app {

GaCase::GaCase(ga::GaConfig config, const core::EvaluationProblem& problem,
               core::BatchEvaluator& evaluator, std::optional<ga::GaState> resume)
    : algorithm_(std::move(config), problem, evaluator) {
  if (!resume) {
    state_ = algorithm_.initialize();
  } else {
    state_ = std::move(*resume);
    algorithm_.check_compatible(state_);
  }
}

}  // namespace vssga::app
