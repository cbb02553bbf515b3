#pragma once
/// `vssga report DIR`: what a sweep says about the variable search space.

#include <filesystem>

#include "vssga/app/plot/plots.hpp"

namespace vssga::app {

/// Reads DIR/results.csv and every finished run's history (DIR/runs/<id>/case<N>/history.csv)
/// and writes DIR/report.md with PNG/SVG plots under DIR/plots/: per group of runs (the same
/// values of every axis but seed and vss; usually one group per case) the median and
/// inter-quartile band of best Ev against generation for VSS on and off, the distributions of
/// the final best Ev and of the generations to come within 1% of each run's final best, the
/// two-sided Mann-Whitney U test of both (p-values, effect sizes), and the best Ev per case
/// over all runs (the layout of the publication's Table 2). Returns the report's path.
/// Throws core::InputError naming the file for a missing or malformed results file or history.
/// Group labels (axis values from results.csv) reach gnuplot only as gnuplot_text; a plot that
/// cannot be rendered is a warning (render_plot) under `plot_options`.
std::filesystem::path write_sweep_report(const std::filesystem::path& dir,
                                         const PlotOptions& plot_options = {});

}  // namespace vssga::app
