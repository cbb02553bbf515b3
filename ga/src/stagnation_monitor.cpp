#include "vssga/ga/stagnation_monitor.hpp"

#include <cmath>
#include <utility>

#include "vssga/core/error.hpp"

namespace vssga::ga {
namespace {

constexpr int kMaxGenerations = 10'000'000;

void check_generations(int value, std::string_view prefix, std::string_view name) {
  if (value < 1 || value > kMaxGenerations) {
    throw core::InputError(fmt::format("{}{}", prefix, name),
                           fmt::format("1 to {}", kMaxGenerations), fmt::format("{}", value));
  }
}

}  // namespace

void StagnationConfig::validate(std::size_t dimension, std::string_view prefix,
                                const SearchSpace& original) const {
  check_generations(window_generations, prefix, "window_generations");
  check_generations(narrowed_generations, prefix, "narrowed_generations");
  if (!(relative_tolerance >= 0.0 && relative_tolerance < 1.0)) {
    throw core::InputError(fmt::format("{}relative_tolerance", prefix), "a value in [0, 1)",
                           core::format_number(relative_tolerance));
  }
  if (!enabled) return;  // the half-widths are never used then
  if (half_widths.size() != dimension) {
    throw core::InputError(fmt::format("{}half_widths", prefix),
                           fmt::format("{} values (one per gene)", dimension),
                           fmt::format("{}", half_widths.size()));
  }
  for (std::size_t i = 0; i < half_widths.size(); ++i) {
    if (!(std::isfinite(half_widths[i]) && half_widths[i] > 0.0)) {
      throw core::InputError(fmt::format("{}half_widths[{}]", prefix, i), "a finite value > 0",
                             core::format_number(half_widths[i]));
    }
  }
  if (mode != NarrowingMode::Recentred) return;
  if (hard_limits.size() != dimension) {
    throw core::InputError(fmt::format("{}hard_limits", prefix),
                           fmt::format("{} intervals (one per gene)", dimension),
                           fmt::format("{}", hard_limits.size()));
  }
  const bool check_original = original.dimension() == dimension;
  for (std::size_t i = 0; i < hard_limits.size(); ++i) {
    const auto [lo, hi] = hard_limits[i];
    const auto field = [&](std::string_view member) {
      return fmt::format("{}hard_limits[{}].{}", prefix, i, member);
    };
    if (!std::isfinite(lo)) {
      throw core::InputError(field("lo"), "a finite number", core::format_number(lo));
    }
    if (!std::isfinite(hi) || !(lo < hi) || !std::isfinite(hi - lo)) {
      throw core::InputError(field("hi"), fmt::format("a finite value greater than lo = {}", lo),
                             core::format_number(hi));
    }
    if (check_original) {
      const Interval& in = original.interval(i);
      if (lo > in.lo) {
        throw core::InputError(field("lo"),
                               fmt::format("a limit <= the original lower bound {}", in.lo),
                               core::format_number(lo));
      }
      if (hi < in.hi) {
        throw core::InputError(field("hi"),
                               fmt::format("a limit >= the original upper bound {}", in.hi),
                               core::format_number(hi));
      }
    }
  }
}

std::string_view to_string(NarrowingMode mode) noexcept {
  return mode == NarrowingMode::Recentred ? "recentred" : "confined";
}

std::string_view to_string(VssState state) noexcept {
  return state == VssState::Narrowed ? "narrowed" : "normal";
}

StagnationMonitor::StagnationMonitor(StagnationConfig config, StagnationState state)
    : config_(std::move(config)), state_(state) {}

StagnationState StagnationMonitor::initial_state(double initial_best_cost) noexcept {
  return StagnationState{.reference_best_cost = initial_best_cost};
}

bool StagnationMonitor::improved(double best_cost) const noexcept {
  const double reference = state_.reference_best_cost;
  return best_cost < reference - config_.relative_tolerance * std::fabs(reference);
}

std::optional<Transition> StagnationMonitor::update(int generation, double best_cost,
                                                    std::span<const double> best_x,
                                                    const SearchSpace& original) {
  if (!config_.enabled) return std::nullopt;
  StagnationState next = state_;
  const bool better = improved(best_cost);
  if (better) next.reference_best_cost = best_cost;

  std::optional<Transition> transition;
  if (state_.state == VssState::Normal) {
    next.stagnant_generations = better ? 0 : state_.stagnant_generations + 1;
    if (next.stagnant_generations >= config_.window_generations) {
      transition =
          Transition{generation, VssState::Normal, VssState::Narrowed,
                     config_.mode == NarrowingMode::Recentred
                         ? SearchSpace::recentred_around(best_x, config_.half_widths,
                                                         config_.hard_limits, original.bits())
                         : SearchSpace::narrowed_around(best_x, config_.half_widths, original)};
      next.state = VssState::Narrowed;
      next.narrowed_generations = 0;
    }
  } else {
    next.narrowed_generations = better ? 0 : state_.narrowed_generations + 1;
    if (better || next.narrowed_generations >= config_.narrowed_generations) {
      transition = Transition{generation, VssState::Narrowed, VssState::Normal, original};
      next.state = VssState::Normal;
      next.stagnant_generations = 0;  // the method: the counter restarts on return
      next.narrowed_generations = 0;
    }
  }
  state_ = next;  // committed only now: a throwing narrowed_around leaves the state unchanged
  return transition;
}

}  // namespace vssga::ga

fmt::format_context::iterator fmt::formatter<vssga::ga::Transition>::format(
    const vssga::ga::Transition& transition, fmt::format_context& ctx) const {
  return fmt::format_to(ctx.out(), "generation {}: {} -> {}, space {}", transition.generation,
                        transition.from, transition.to, transition.space_after);
}
