#pragma once
/// Shared fixtures of the GA tests: the gains-shaped search space and cheap synthetic problems.

#include <atomic>
#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "vssga/core/evaluation_problem.hpp"
#include "vssga/ga/ga_config.hpp"
#include "vssga/ga/ga_state.hpp"

namespace vssga::ga::test {

/// Six 8-bit genes on [50, 220] then six 16-bit genes on [1000, 35000]: the 144-bit layout of
/// docs/METHOD.md, built here because ga itself is robot-agnostic.
inline SearchSpace gains_space() {
  std::vector<Interval> intervals(6, Interval{50.0, 220.0});
  intervals.insert(intervals.end(), 6, Interval{1000.0, 35000.0});
  std::vector<int> bits(6, 8);
  bits.insert(bits.end(), 6, 16);
  return SearchSpace(std::move(intervals), std::move(bits));
}

inline std::vector<double> six_and_six(double first, double second) {
  std::vector<double> v(6, first);
  v.insert(v.end(), 6, second);
  return v;
}

/// A small run on the gains space: population 20, 15 generations; short VSS windows and a 10%
/// improvement threshold, so that a run on the sphere below goes through several transitions.
inline GaConfig small_config() {
  GaConfig config;
  config.population = 20;
  config.elites = 3;
  config.generations = 15;
  config.seed = 12345;
  config.space = gains_space();
  config.initial_center = six_and_six(200.0, 10000.0);
  config.initial_half_widths = six_and_six(20.0, 5000.0);
  config.stagnation.window_generations = 2;
  config.stagnation.narrowed_generations = 2;
  config.stagnation.relative_tolerance = 0.1;
  config.stagnation.half_widths = six_and_six(50.0, 10000.0);
  return config;
}

/// Shifted, scaled sphere: a cost that depends only on x, minimum 0 at `target`. Counts its
/// calls; points with x[0] above `penalty_above` return the penalty 1e3 as penalized; an armed
/// `fail` makes every call throw.
class ShiftedSphere : public core::EvaluationProblem {
 public:
  ShiftedSphere() : target_(six_and_six(120.0, 20000.0)), scale_(six_and_six(170.0, 34000.0)) {}

  [[nodiscard]] std::size_t dimension() const override { return target_.size(); }
  [[nodiscard]] std::unique_ptr<core::EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<core::EvaluationWorkspace>();
  }
  [[nodiscard]] core::EvaluationResult evaluate(std::span<const double> x,
                                                core::EvaluationWorkspace&) const override {
    calls.fetch_add(1, std::memory_order_relaxed);
    if (fail.load()) throw std::runtime_error("armed failure");
    if (x[0] > penalty_above) return {1e3, true};
    double cost = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double d = (x[i] - target_[i]) / scale_[i];
      cost += d * d;
    }
    return {cost, false};
  }

  double penalty_above = 1e300;
  mutable std::atomic<long> calls{0};
  std::atomic<bool> fail{false};

 private:
  std::vector<double> target_;
  std::vector<double> scale_;
};

/// The same cost everywhere: the best never improves, so the monitor cycles on its timers.
class FlatProblem : public core::EvaluationProblem {
 public:
  [[nodiscard]] std::size_t dimension() const override { return 12; }
  [[nodiscard]] std::unique_ptr<core::EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<core::EvaluationWorkspace>();
  }
  [[nodiscard]] core::EvaluationResult evaluate(std::span<const double>,
                                                core::EvaluationWorkspace&) const override {
    return {1.0, false};
  }
};

/// `state` with every wall_time_s zeroed: the comparable, deterministic part.
inline GaState without_timing(GaState state) {
  for (GenerationRecord& record : state.history) record.wall_time_s = 0.0;
  return state;
}

}  // namespace vssga::ga::test
