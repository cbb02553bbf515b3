#pragma once
/// Sample quantiles for reports. Pure functions.

#include <span>

namespace vssga::app {

/// The p-quantile (0 <= p <= 1) of `values` by linear interpolation between order statistics
/// (Hyndman-Fan type 7, R's and NumPy's default): h = (n - 1) p, x[floor h] + (h - floor h)
/// (x[floor h + 1] - x[floor h]) of the sorted values. Throws std::invalid_argument for an
/// empty sample or p outside [0, 1].
[[nodiscard]] double quantile(std::span<const double> values, double p);

}  // namespace vssga::app
