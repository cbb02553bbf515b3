#pragma once
/// The data behind the reports' convergence plots: the median and inter-quartile band of the
/// best-so-far Ev of a set of runs at each point of a common axis.

#include <cstddef>
#include <string>
#include <vector>

#include "vssga/app/report/report_input.hpp"

namespace vssga::app {

/// Appends " median q1 q3" of the best-so-far Ev at generation index k over `runs` (" NaN NaN
/// NaN" when no run reached it) to `data`, widening [lo, hi] to the band: one cell of a row
/// of a convergence plot's data file.
void append_median_band(std::string& data, const std::vector<const ReportedRun*>& runs,
                        std::size_t k, double& lo, double& hi);

}  // namespace vssga::app
