#pragma once
/// The tables of the many-arm report besides its tests, as Markdown: the generation sizes of a
/// group's arms, their best gains, the best Ev per case and arm (Table 2 layout) and the
/// publication's orderings of the cases.

#include <optional>
#include <string>
#include <vector>

#include "vssga/app/report/arm_groups.hpp"
#include "vssga/app/report/best_gains.hpp"
#include "vssga/app/report/report_input.hpp"

namespace vssga::app {

/// Arms whose median evaluations per generation differ by more than this factor have
/// generations of different sizes: a generation is then no common unit of effort.
inline constexpr double kGenerationSizeTolerance = 1.25;

/// Each arm's median over its runs of evaluations_per_generation; nullopt for an arm without
/// a run of more than generation 0.
[[nodiscard]] std::vector<std::optional<double>> median_evaluations_per_generation(
    const ArmGroup& group);

/// Whether the largest of `sizes` exceeds the smallest by more than kGenerationSizeTolerance
/// (or the smallest is 0 and the largest not); false with fewer than two sizes.
[[nodiscard]] bool generation_sizes_differ(const std::vector<std::optional<double>>& sizes);

/// A paragraph: each arm's evaluations per generation and, when two or more arms have one,
/// whether generations or only evaluations compare the arms of the group.
[[nodiscard]] std::string generation_size_note(const ArmGroup& group);

/// The best gains of each arm of the group (summarise_best_gains): under-damped axes, runs
/// outside the original search space and how far. `gains[i]` belongs to sweep.runs[i].
[[nodiscard]] std::string best_gains_table(const ArmGroup& group, const SweepResults& sweep,
                                           const std::vector<RunGains>& gains);

/// The Table 2 layout: one row per arm, one column per case, the best final Ev of the arm's
/// runs of that case.
[[nodiscard]] std::string best_ev_per_case_table(const SweepResults& sweep, const SweepArms& arms);

/// One row per arm, one column per ordering of publication_orderings that the sweep's cases
/// allow: "yes (m1 < m2)" or "no (m1 >= m2)" on the medians of the final best Ev of the arm's
/// runs of each case, "-" where the arm lacks one of the two; a sentence instead of a table
/// when the sweep has no such pair of cases.
[[nodiscard]] std::string case_ordering_table(const SweepResults& sweep, const SweepArms& arms);

}  // namespace vssga::app
