#pragma once
/// Serial, deterministic summary statistics (never a parallel reduction: the order of
/// floating-point additions must not depend on the thread count).

#include <span>

namespace vssga::core {

/// Summary of a non-empty sample.
struct Summary {
  double min = 0.0;
  double max = 0.0;
  double mean = 0.0;
  /// Middle value; for an even count the mean of the two middle values.
  double median = 0.0;
};

/// Arithmetic mean, summed left to right. Throws std::invalid_argument when empty.
[[nodiscard]] double mean(std::span<const double> values);

/// Median (see `Summary::median`). Throws std::invalid_argument when empty.
[[nodiscard]] double median(std::span<const double> values);

/// All of the above in one pass plus a sort of a copy. Throws std::invalid_argument when empty.
/// Precondition: no NaN (the order would be undefined).
[[nodiscard]] Summary summarize(std::span<const double> values);

}  // namespace vssga::core
