#pragma once
/// The many-arm report of a sweep (`vssga report DIR --arms AXIS [--reference ARM]`).

#include <filesystem>

#include "vssga/app/plot/plots.hpp"
#include "vssga/app/report/report_input.hpp"
#include "vssga/app/report/sweep_report.hpp"

namespace vssga::app {

/// Writes DIR/report.md and DIR/plots/ for `sweep` (read from DIR) as
/// write_sweep_report(dir, arms) describes; returns the report's path. Throws
/// core::InputError naming "--arms" or "--reference" for an axis or arm the sweep lacks.
std::filesystem::path write_arms_report(const std::filesystem::path& dir, const SweepResults& sweep,
                                        const ReportArms& arms, const PlotOptions& plot_options);

}  // namespace vssga::app
