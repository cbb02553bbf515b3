#include "vssga/app/tune/gain_tuning_problem.hpp"

#include <cassert>
#include <utility>

namespace vssga::app {
namespace {

struct SimulationScratch final : core::EvaluationWorkspace {
  sim::SimulationWorkspace simulation;
};

}  // namespace

sim::Gains gains_from_point(std::span<const double> x) {
  assert(x.size() == kGainCount);
  sim::Gains gains;
  for (int i = 0; i < 6; ++i) {
    gains.kv[i] = x[static_cast<std::size_t>(i)];
    gains.kp[i] = x[static_cast<std::size_t>(i) + 6];
  }
  return gains;
}

GainTuningProblem::GainTuningProblem(std::shared_ptr<const sim::Simulator> simulator)
    : simulator_(std::move(simulator)) {}

std::unique_ptr<core::EvaluationWorkspace> GainTuningProblem::make_workspace() const {
  return std::make_unique<SimulationScratch>();
}

core::EvaluationResult GainTuningProblem::evaluate(std::span<const double> x,
                                                   core::EvaluationWorkspace& ws) const {
  auto& scratch = static_cast<SimulationScratch&>(ws);
  const sim::SimulationOutcome outcome = simulator_->run(gains_from_point(x), scratch.simulation);
  return {outcome.ev, outcome.diverged};
}

}  // namespace vssga::app
