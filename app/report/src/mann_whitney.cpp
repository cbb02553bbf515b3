#include "vssga/app/report/mann_whitney.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace vssga::app {

double normal_upper_tail(double z) {
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

MannWhitneyResult mann_whitney_u(std::span<const double> x, std::span<const double> y) {
  if (x.empty() || y.empty())
    throw std::invalid_argument("mann_whitney_u: both samples must be non-empty");
  const std::size_t n = x.size() + y.size();
  std::vector<double> values(x.begin(), x.end());
  values.insert(values.end(), y.begin(), y.end());
  for (const double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("mann_whitney_u: values must be finite");
  }
  // Doubled midranks (integers): a tie group occupying ranks a..b gets a + b.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<long long> rank2(n);
  double tie_term = 0;
  MannWhitneyResult r;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && values[order[j + 1]] == values[order[i]]) ++j;
    const long long doubled = static_cast<long long>(i + 1 + j + 1);
    for (std::size_t k = i; k <= j; ++k) rank2[order[k]] = doubled;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    if (j > i) r.ties = true;
    i = j + 1;
  }
  r.n_x = x.size();
  r.n_y = y.size();
  const double nx = static_cast<double>(r.n_x), ny = static_cast<double>(r.n_y),
               nd = static_cast<double>(n);
  long long sum2_x = 0;
  for (std::size_t i = 0; i < r.n_x; ++i) sum2_x += rank2[i];
  r.u_x = static_cast<double>(sum2_x) / 2.0 - nx * (nx + 1) / 2.0;
  r.u_y = nx * ny - r.u_x;
  r.u = std::min(r.u_x, r.u_y);
  r.prob_x_less = r.u_y / (nx * ny);
  r.rank_biserial = (r.u_y - r.u_x) / (nx * ny);

  const double variance = nx * ny / 12.0 * ((nd + 1) - (n > 1 ? tie_term / (nd * (nd - 1)) : 0.0));
  const double d = r.u_x - nx * ny / 2.0;
  if (variance > 0) {
    const double corrected = std::max(std::abs(d) - 0.5, 0.0);
    r.z = std::copysign(corrected, d) / std::sqrt(variance);
    r.p_normal = std::min(1.0, 2.0 * normal_upper_tail(std::abs(r.z)));
  }

  if (n <= kExactLimit) {
    // count[k][s]: subsets of k of the n doubled ranks summing to s (0/1 knapsack, k descending).
    const long long max_sum = std::accumulate(rank2.begin(), rank2.end(), 0LL);
    const std::size_t width = static_cast<std::size_t>(max_sum) + 1;
    std::vector<double> count((r.n_x + 1) * width, 0.0);
    count[0] = 1.0;
    for (std::size_t item = 0; item < n; ++item) {
      const std::size_t w = static_cast<std::size_t>(rank2[item]);
      for (std::size_t k = std::min(item + 1, r.n_x); k >= 1; --k) {
        double* to = &count[k * width];
        const double* from = &count[(k - 1) * width];
        for (std::size_t s = width; s-- > w;) to[s] += from[s - w];
      }
    }
    const double* dist = &count[r.n_x * width];
    const double total = std::accumulate(dist, dist + width, 0.0);
    const std::size_t observed = static_cast<std::size_t>(sum2_x);
    const double le = std::accumulate(dist, dist + observed + 1, 0.0) / total;
    const double ge = std::accumulate(dist + observed, dist + width, 0.0) / total;
    r.p_exact = std::min(1.0, 2.0 * std::min(le, ge));
  }
  r.p = r.p_exact.value_or(r.p_normal);
  return r;
}

std::vector<double> holm_adjusted(std::span<const double> p) {
  for (const double v : p) {
    if (!(v >= 0.0 && v <= 1.0)) {
      throw std::invalid_argument(fmt::format("holm_adjusted: p = {} is outside [0, 1]", v));
    }
  }
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - j) * p[order[j]]));
    out[order[j]] = running;
  }
  return out;
}

}  // namespace vssga::app
