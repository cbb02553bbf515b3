#pragma once
/// How fast a run converged, from its history: the generation and the number of evaluations
/// at which its best-so-far Ev first came within 1% of its final best, and its best-so-far
/// after a given number of evaluations. Pure functions.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace vssga::app {

/// The index of the first generation (0: the initial population) whose best-so-far Ev is
/// within 1% of the last one, best[g] <= final + 0.01 |final| with final = best.back(): the
/// sweep's generations_to_1pct. Throws std::invalid_argument for an empty history.
[[nodiscard]] std::size_t generation_within_1pct(std::span<const double> best_ev);

/// The running sum of the evaluations of each generation: the evaluations made by the end of
/// each generation, generation 0 included.
[[nodiscard]] std::vector<double> cumulative_evaluations(std::span<const double> evaluations);

/// The evaluations made by the end of generation_within_1pct(best_ev): the running sum of
/// `evaluations` (those of each generation) through it, generation 0 included. Throws
/// std::invalid_argument for an empty history or sizes that differ.
[[nodiscard]] double evaluations_to_1pct(std::span<const double> best_ev,
                                         std::span<const double> evaluations);

/// The best-so-far Ev after `e` evaluations: that of the last generation whose cumulative
/// evaluations (`evaluations_so_far`, non-decreasing) are <= e, so a run that stopped earlier
/// keeps its final best; nullopt when not even generation 0 had finished by then.
[[nodiscard]] std::optional<double> best_ev_after_evaluations(
    std::span<const double> best_ev, std::span<const double> evaluations_so_far, double e);

/// Evaluations per generation after the initial population: (total - generation 0's) /
/// (generations - 1), the size of one generation of the run's optimiser; nullopt for a run of
/// generation 0 only.
[[nodiscard]] std::optional<double> evaluations_per_generation(
    std::span<const double> evaluations_so_far);

}  // namespace vssga::app
