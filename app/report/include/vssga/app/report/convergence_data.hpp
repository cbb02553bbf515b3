#pragma once
/// The data behind the reports' convergence plots: the median and inter-quartile band of the
/// best-so-far Ev of a set of runs at each point of a common axis, generations or evaluations.

#include <cstddef>
#include <string>
#include <vector>

#include "vssga/app/report/report_input.hpp"

namespace vssga::app {

/// The best-so-far Ev of every run of `runs` at generation index k, of the runs that reached
/// it, in run order.
[[nodiscard]] std::vector<double> best_ev_at_generation(const std::vector<const ReportedRun*>& runs,
                                                        std::size_t k);

/// The best-so-far Ev of every run of `runs` after `e` evaluations (best_ev_after_evaluations:
/// that of its last generation finished by then), of the runs whose generation 0 had finished
/// by then, in run order.
[[nodiscard]] std::vector<double> best_ev_at_evaluations(
    const std::vector<const ReportedRun*>& runs, double e);

/// Appends " median q1 q3" of `sample` to `data` (" NaN NaN NaN" when it is empty), widening
/// [lo, hi] to the band: one cell of a row of a convergence plot's data file.
void append_median_band(std::string& data, const std::vector<double>& sample, double& lo,
                        double& hi);

/// The most points of an evaluation grid.
inline constexpr std::size_t kEvaluationGridPoints = 200;

/// The evaluation counts at which a convergence plot against evaluations samples `runs`: the
/// integers from the fewest evaluations of any run's generation 0 to the most of any run's
/// whole history, all of them when there are at most kEvaluationGridPoints, else
/// kEvaluationGridPoints of them evenly spaced (rounded) with both ends kept. Empty when no
/// run has a history.
[[nodiscard]] std::vector<double> evaluation_grid(const std::vector<const ReportedRun*>& runs);

}  // namespace vssga::app
