#include "vssga/app/report/convergence_data.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "vssga/app/report/quantiles.hpp"

namespace vssga::app {

void append_median_band(std::string& data, const std::vector<const ReportedRun*>& runs,
                        std::size_t k, double& lo, double& hi) {
  std::vector<double> at;
  for (const ReportedRun* r : runs) {
    if (k < r->best_ev_history.size()) at.push_back(r->best_ev_history[k]);
  }
  if (at.empty()) {
    data += " NaN NaN NaN";
    return;
  }
  const double q1 = quantile(at, 0.25), q3 = quantile(at, 0.75);
  lo = std::min(lo, q1);
  hi = std::max(hi, q3);
  data += fmt::format(" {} {} {}", quantile(at, 0.5), q1, q3);
}

}  // namespace vssga::app
