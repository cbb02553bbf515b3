#include "vssga/core/statistics.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace vssga::core {
namespace {

void require_non_empty(std::span<const double> values, const char* function) {
  if (values.empty()) throw std::invalid_argument(std::string(function) + ": empty sample");
}

double median_of_sorted(const std::vector<double>& sorted) {
  const std::size_t n = sorted.size();
  const std::size_t mid = n / 2;
  return n % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
}

}  // namespace

double mean(std::span<const double> values) {
  require_non_empty(values, "mean");
  double sum = 0.0;
  for (const double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double median(std::span<const double> values) {
  require_non_empty(values, "median");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  return median_of_sorted(sorted);
}

Summary summarize(std::span<const double> values) {
  require_non_empty(values, "summarize");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  return Summary{.min = sorted.front(),
                 .max = sorted.back(),
                 .mean = mean(values),
                 .median = median_of_sorted(sorted)};
}

}  // namespace vssga::core
