#pragma once
/// What the best gains of a set of runs look like (issue 11): how many of their axes are
/// under-damped, how many runs left the original search space and how far.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace vssga::app {

/// A run's original search space, [gains] of its config.toml. The defaults are TuneConfig's
/// (a test keeps them equal): the report room does not link the tune room.
struct GainBounds {
  double kv_min = 50, kv_max = 220, kp_min = 1000, kp_max = 35000;
};

/// The [gains] kv_min, kv_max, kp_min, kp_max of a tune configuration's text (`source` names
/// it in errors); a key that is absent keeps its default, as vssga tune reads it. Throws
/// core::InputError "<source>:<line>:<column>" for malformed TOML, and "<source>: gains.kv_max"
/// for [gains] not a table, a value that is not a finite number > 0, or a max not above its min.
[[nodiscard]] GainBounds parse_gain_bounds(const std::string& config_text,
                                           const std::string& source);

/// parse_gain_bounds of run_dir/config.toml (a bounded read, refused naming "DIR" when
/// missing or unreadable).
[[nodiscard]] GainBounds read_gain_bounds(const std::filesystem::path& run_dir);

/// One run's best gains and its original search space.
struct RunGains {
  std::array<double, 6> kv{}, kp{};
  GainBounds bounds;
};

/// The axes i with Kv_i < 2 sqrt(Kp_i): with the controller's error dynamics e'' + Kv e' +
/// Kp e = 0 such an axis is under-damped (oscillates).
[[nodiscard]] int underdamped_axes(const RunGains& run);

/// Whether any of the 12 gains lies outside [kv_min, kv_max] or [kp_min, kp_max].
[[nodiscard]] bool outside_original_space(const RunGains& run);

/// What the best gains of a set of runs look like.
struct BestGainsSummary {
  std::size_t runs = 0;
  /// Under-damped axes over all 6 x runs axes, and the runs with at least one.
  std::size_t underdamped_axes = 0, runs_underdamped = 0;
  /// Runs with any gain outside their original search space.
  std::size_t runs_outside = 0;
  /// The largest Kv_i / kv_max and Kp_i / kp_max over every axis and run (each run divided by
  /// its own bounds), and the median over runs of max_i Kp_i / kp_max. 0 without runs.
  double max_kv_ratio = 0, max_kp_ratio = 0, median_max_kp_ratio = 0;
};

[[nodiscard]] BestGainsSummary summarise_best_gains(const std::vector<RunGains>& runs);

}  // namespace vssga::app
