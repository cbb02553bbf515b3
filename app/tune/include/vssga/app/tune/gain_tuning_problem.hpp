#pragma once
/// The one class that knows both the GA and the simulator: 12 decision variables
/// (Kv1..Kv6, Kp1..Kp6) -> gains -> closed-loop simulation -> Ev.

#include <memory>

#include "vssga/core/contained_problem.hpp"
#include "vssga/core/evaluation_problem.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// Number of decision variables: six Kv then six Kp.
inline constexpr std::size_t kGainCount = 12;

/// Gains from the GA's point x = (Kv1..Kv6, Kp1..Kp6).
[[nodiscard]] sim::Gains gains_from_point(std::span<const double> x);

/// The handler a case's core::ContainedProblem calls with its first failed evaluation (an
/// exception or a non-finite Ev, given the penalty): logs it as an error with the case, the
/// gains (Kv, Kp) and the cause, and says that further failures are only counted. Shared by
/// `vssga tune` and Python's `tune(out=None)`, so both say the same.
[[nodiscard]] core::ContainedProblem::FailureHandler log_first_failure(int case_number);

class GainTuningProblem final : public core::EvaluationProblem {
 public:
  /// `lanes`: gain sets simulated at once in SIMD lanes (the `--lanes` / `simulation.lanes`
  /// setting): 0 = automatic (the machine's widest instruction set), 1 = scalar, 2, 4 or 8.
  /// Results are bit-identical for every value. Throws core::InputError ("lanes") otherwise.
  explicit GainTuningProblem(std::shared_ptr<const sim::Simulator> simulator, int lanes = 0);

  [[nodiscard]] std::size_t dimension() const override { return kGainCount; }
  [[nodiscard]] std::unique_ptr<core::EvaluationWorkspace> make_workspace() const override;
  /// Ev of the gains; a diverged run is `penalized` with the simulator's penalty.
  [[nodiscard]] core::EvaluationResult evaluate(std::span<const double> x,
                                                core::EvaluationWorkspace& ws) const override;
  /// The lane kernel's width (1 for the scalar path).
  [[nodiscard]] std::size_t batch_width() const override {
    return static_cast<std::size_t>(kernel_.width);
  }
  /// Up to batch_width() points at once through sim::Simulator::run_batch.
  void evaluate_batch(std::span<const double> points, std::span<core::EvaluationResult> out,
                      core::EvaluationWorkspace& ws) const override;
  [[nodiscard]] sim::LaneKernel lane_kernel() const noexcept { return kernel_; }

  [[nodiscard]] const sim::Simulator& simulator() const noexcept { return *simulator_; }

 private:
  std::shared_ptr<const sim::Simulator> simulator_;
  sim::LaneKernel kernel_;
};

}  // namespace vssga::app
