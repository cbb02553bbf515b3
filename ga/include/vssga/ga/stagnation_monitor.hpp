#pragma once
/// The variable-search-space (VSS) state machine of docs/METHOD.md section 6.
///
///   NORMAL --(best not improved for W consecutive generations)--> NARROWED
///   NARROWED --(best improves, or T generations without improvement)--> NORMAL
///
/// "Improved" means best < reference - relative_tolerance * |reference|, where reference is the
/// best cost at the last counted improvement; with the default tolerance 0 it is the published
/// rule (the best strictly decreases). Entering NARROWED centres the space on the best-so-far
/// gains with the configured half-widths, intersected with the original bounds ("confined") or
/// with the hard limits only ("recentred", so the space may leave the original one); leaving it
/// restores the original bounds and restarts the stagnation counter.

#include <fmt/format.h>

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "vssga/ga/search_space.hpp"

namespace vssga::ga {

/// How a narrowed interval is bounded (docs/METHOD.md section 6).
enum class NarrowingMode {
  /// [best_i - h_i, best_i + h_i] intersected with the original interval i.
  Confined,
  /// [best_i - h_i, best_i + h_i] intersected with the hard limit i only.
  Recentred,
};

/// "confined" / "recentred".
[[nodiscard]] std::string_view to_string(NarrowingMode mode) noexcept;

/// Stagnation monitor settings (defaults: docs/METHOD.md section 6).
struct StagnationConfig {
  /// Off: the space never changes (the "VSS off" baseline).
  bool enabled = true;
  /// W: consecutive generations without improvement that trigger narrowing.
  int window_generations = 10;
  /// T: generations spent narrowed without improvement before the original space returns.
  int narrowed_generations = 10;
  /// Half-width of the narrowed interval per gene, in the gene's unit (one per gene, > 0).
  std::vector<double> half_widths;
  /// Minimum relative decrease of the best cost that counts as improvement, in [0, 1).
  double relative_tolerance = 0.0;
  /// Which reading of the narrowing; Confined (the library default) needs no hard limits.
  NarrowingMode mode = NarrowingMode::Confined;
  /// Recentred only: per gene, the interval no narrowed space may leave (finite, lo < hi, and
  /// containing the original interval). Unused (may be empty) when Confined.
  std::vector<Interval> hard_limits;

  /// Throws InputError naming "<prefix><field>" for W or T outside 1..10^7, a tolerance outside
  /// [0, 1) and, when enabled, half_widths not of size `dimension` or not finite and > 0; when
  /// enabled and Recentred, hard_limits not of size `dimension` ("<prefix>hard_limits") or a
  /// limit not finite, lo >= hi, or not containing `original`'s interval
  /// ("<prefix>hard_limits[i].lo" / ".hi"). `original` may be omitted (empty) by callers that
  /// check containment themselves.
  void validate(std::size_t dimension, std::string_view prefix = {},
                const SearchSpace& original = {}) const;
};

enum class VssState { Normal, Narrowed };

/// "normal" / "narrowed".
[[nodiscard]] std::string_view to_string(VssState state) noexcept;

/// One change of search space.
struct Transition {
  /// The generation whose best cost triggered the change; its record already shows `to`.
  int generation = 0;
  VssState from = VssState::Normal;
  VssState to = VssState::Normal;
  /// The space the population is re-encoded into.
  SearchSpace space_after;

  friend bool operator==(const Transition&, const Transition&) = default;
};

/// The monitor's complete state: a plain value, so it can be checkpointed and restored.
struct StagnationState {
  VssState state = VssState::Normal;
  /// Consecutive generations without improvement while NORMAL.
  int stagnant_generations = 0;
  /// Generations without improvement since entering NARROWED.
  int narrowed_generations = 0;
  /// Best cost at the last counted improvement.
  double reference_best_cost = 0.0;

  friend bool operator==(const StagnationState&, const StagnationState&) = default;
};

/// A pure state machine: the output depends only on the configuration, the state and the
/// arguments. Copyable value; not thread-safe to mutate concurrently.
class StagnationMonitor {
 public:
  /// Validates nothing: call `config.validate(dimension)` first (GaConfig::validate does).
  explicit StagnationMonitor(StagnationConfig config, StagnationState state = {});

  /// The state at the start of a run whose generation 0 has best cost `initial_best_cost`.
  [[nodiscard]] static StagnationState initial_state(double initial_best_cost) noexcept;

  /// Feeds the best-so-far cost after `generation`; returns the transition it causes, if any.
  /// `best_x` is the best-so-far point (the centre of a narrowed space, which may lie outside
  /// `original` after a recentred narrowing) and `original` the configured space. Does nothing
  /// (returns nullopt) when the monitor is disabled. Throws InputError if narrowing around best_x
  /// is impossible (see SearchSpace::narrowed_around / recentred_around); the state is unchanged
  /// then.
  std::optional<Transition> update(int generation, double best_cost, std::span<const double> best_x,
                                   const SearchSpace& original);

  [[nodiscard]] const StagnationState& state() const noexcept { return state_; }
  [[nodiscard]] const StagnationConfig& config() const noexcept { return config_; }

 private:
  [[nodiscard]] bool improved(double best_cost) const noexcept;

  StagnationConfig config_;
  StagnationState state_;
};

}  // namespace vssga::ga

/// Prints "normal" / "narrowed".
template <>
struct fmt::formatter<vssga::ga::VssState> : fmt::formatter<std::string_view> {
  auto format(vssga::ga::VssState state, fmt::format_context& ctx) const {
    return fmt::formatter<std::string_view>::format(vssga::ga::to_string(state), ctx);
  }
};

/// Prints "generation 12: normal -> narrowed, space {[50, 150]/8, ...}".
template <>
struct fmt::formatter<vssga::ga::Transition> {
  constexpr auto parse(fmt::format_parse_context& ctx) { return ctx.begin(); }
  fmt::format_context::iterator format(const vssga::ga::Transition& transition,
                                       fmt::format_context& ctx) const;
};
