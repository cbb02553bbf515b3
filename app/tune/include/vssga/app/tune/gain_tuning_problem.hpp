#pragma once
/// The one class that knows both the GA and the simulator: 12 decision variables
/// (Kv1..Kv6, Kp1..Kp6) -> gains -> closed-loop simulation -> Ev.

#include <memory>

#include "vssga/core/evaluation_problem.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// Number of decision variables: six Kv then six Kp.
inline constexpr std::size_t kGainCount = 12;

/// Gains from the GA's point x = (Kv1..Kv6, Kp1..Kp6).
[[nodiscard]] sim::Gains gains_from_point(std::span<const double> x);

class GainTuningProblem final : public core::EvaluationProblem {
 public:
  explicit GainTuningProblem(std::shared_ptr<const sim::Simulator> simulator);

  [[nodiscard]] std::size_t dimension() const override { return kGainCount; }
  [[nodiscard]] std::unique_ptr<core::EvaluationWorkspace> make_workspace() const override;
  /// Ev of the gains; a diverged run is `penalized` with the simulator's penalty.
  [[nodiscard]] core::EvaluationResult evaluate(std::span<const double> x,
                                                core::EvaluationWorkspace& ws) const override;

  [[nodiscard]] const sim::Simulator& simulator() const noexcept { return *simulator_; }

 private:
  std::shared_ptr<const sim::Simulator> simulator_;
};

}  // namespace vssga::app
