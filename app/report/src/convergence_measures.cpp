#include "vssga/app/report/convergence_measures.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vssga::app {

std::size_t generation_within_1pct(std::span<const double> best_ev) {
  if (best_ev.empty()) throw std::invalid_argument("generation_within_1pct: empty history");
  const double final_best = best_ev.back();
  const double threshold = final_best + 0.01 * std::abs(final_best);
  std::size_t g = 0;
  while (g < best_ev.size() && !(best_ev[g] <= threshold)) ++g;
  return g;
}

std::vector<double> cumulative_evaluations(std::span<const double> evaluations) {
  std::vector<double> out;
  out.reserve(evaluations.size());
  double sum = 0;
  for (const double e : evaluations) out.push_back(sum += e);
  return out;
}

double evaluations_to_1pct(std::span<const double> best_ev, std::span<const double> evaluations) {
  if (best_ev.size() != evaluations.size())
    throw std::invalid_argument("evaluations_to_1pct: one count of evaluations per generation");
  const std::size_t g = generation_within_1pct(best_ev);
  double sum = 0;
  for (std::size_t k = 0; k <= g; ++k) sum += evaluations[k];
  return sum;
}

std::optional<double> best_ev_after_evaluations(std::span<const double> best_ev,
                                                std::span<const double> evaluations_so_far,
                                                double e) {
  if (best_ev.size() != evaluations_so_far.size())
    throw std::invalid_argument("best_ev_after_evaluations: one count per generation");
  // The first generation that had not finished by e; the one before it is the last that had.
  const auto after = std::upper_bound(evaluations_so_far.begin(), evaluations_so_far.end(), e);
  if (after == evaluations_so_far.begin()) return std::nullopt;
  return best_ev[static_cast<std::size_t>(after - evaluations_so_far.begin()) - 1];
}

std::optional<double> evaluations_per_generation(std::span<const double> evaluations_so_far) {
  if (evaluations_so_far.size() < 2) return std::nullopt;
  return (evaluations_so_far.back() - evaluations_so_far.front()) /
         static_cast<double>(evaluations_so_far.size() - 1);
}

}  // namespace vssga::app
