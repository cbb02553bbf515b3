#pragma once
/// The convergence plots of the many-arm report, one group each: every arm's median and
/// inter-quartile band of the best-so-far Ev, against generation and against evaluations.

#include <filesystem>

#include "vssga/app/plot/plots.hpp"
#include "vssga/app/report/arm_groups.hpp"

namespace vssga::app {

/// plots/<slug>_arms_convergence.dat (the generation, then median q1 q3 of each arm; NaN where
/// no run of the arm reached that generation) and its plot.
void write_generation_convergence_plot(const std::filesystem::path& plots, const ArmGroup& group,
                                       const PlotOptions& plot_options);

/// plots/<slug>_arms_convergence_evaluations.dat (the evaluations, then median q1 q3 of each
/// arm; NaN where no run of the arm had finished generation 0) and its plot: each run sampled
/// on evaluation_grid(all runs of the group) by best_ev_at_evaluations, so that arms whose
/// generations differ in size are compared at the same number of simulations.
void write_evaluation_convergence_plot(const std::filesystem::path& plots, const ArmGroup& group,
                                       const PlotOptions& plot_options);

}  // namespace vssga::app
