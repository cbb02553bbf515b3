#pragma once
/// The two-arm report of a sweep (`vssga report DIR`): VSS on against VSS off.

#include <filesystem>

#include "vssga/app/plot/plots.hpp"
#include "vssga/app/report/report_input.hpp"

namespace vssga::app {

/// Writes DIR/report.md and DIR/plots/ for `sweep` (read from DIR) as write_sweep_report(dir)
/// describes; returns the report's path.
std::filesystem::path write_two_arm_report(const std::filesystem::path& dir,
                                           const SweepResults& sweep,
                                           const PlotOptions& plot_options);

}  // namespace vssga::app
