#include "vssga/app/report/convergence_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "vssga/app/report/convergence_measures.hpp"
#include "vssga/app/report/quantiles.hpp"

namespace vssga::app {

std::vector<double> best_ev_at_generation(const std::vector<const ReportedRun*>& runs,
                                          std::size_t k) {
  std::vector<double> at;
  for (const ReportedRun* r : runs) {
    if (k < r->best_ev_history.size()) at.push_back(r->best_ev_history[k]);
  }
  return at;
}

std::vector<double> best_ev_at_evaluations(const std::vector<const ReportedRun*>& runs, double e) {
  std::vector<double> at;
  for (const ReportedRun* r : runs) {
    if (const auto best = best_ev_after_evaluations(r->best_ev_history, r->evaluations_so_far, e))
      at.push_back(*best);
  }
  return at;
}

void append_median_band(std::string& data, const std::vector<double>& sample, double& lo,
                        double& hi) {
  if (sample.empty()) {
    data += " NaN NaN NaN";
    return;
  }
  const double q1 = quantile(sample, 0.25), q3 = quantile(sample, 0.75);
  lo = std::min(lo, q1);
  hi = std::max(hi, q3);
  data += fmt::format(" {} {} {}", quantile(sample, 0.5), q1, q3);
}

std::vector<double> evaluation_grid(const std::vector<const ReportedRun*>& runs) {
  double first = 0, last = 0;
  bool any = false;
  for (const ReportedRun* r : runs) {
    if (r->evaluations_so_far.empty()) continue;
    first = any ? std::min(first, r->evaluations_so_far.front()) : r->evaluations_so_far.front();
    last = any ? std::max(last, r->evaluations_so_far.back()) : r->evaluations_so_far.back();
    any = true;
  }
  if (!any) return {};
  const double span = last - first;  // integers: the counts are sums of integers
  const std::size_t points =
      static_cast<std::size_t>(std::min(span + 1, static_cast<double>(kEvaluationGridPoints)));
  std::vector<double> grid;
  grid.reserve(points);
  for (std::size_t k = 0; k < points; ++k) {
    grid.push_back(points == 1 ? first
                               : first + std::round(span * static_cast<double>(k) /
                                                    static_cast<double>(points - 1)));
  }
  return grid;
}

}  // namespace vssga::app
