#include "vssga/ga/operators.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace vssga::ga {

std::size_t tournament_select(std::span<const double> costs, std::size_t size, core::Rng& rng) {
  if (costs.empty() || size < 1) {
    throw std::invalid_argument(fmt::format(
        "tournament_select: needs a non-empty population and size >= 1, found {} and {}",
        costs.size(), size));
  }
  std::size_t winner = rng.uniform_index(costs.size());
  for (std::size_t k = 1; k < size; ++k) {
    const std::size_t entrant = rng.uniform_index(costs.size());
    if (costs[entrant] < costs[winner] || (costs[entrant] == costs[winner] && entrant < winner)) {
      winner = entrant;
    }
  }
  return winner;
}

void uniform_crossover(Genome& a, Genome& b, double swap_probability, core::Rng& rng) {
  if (a.size() != b.size()) {
    throw std::invalid_argument(
        fmt::format("uniform_crossover: genome sizes differ ({} and {})", a.size(), b.size()));
  }
  for (std::size_t pos = 0; pos < a.size(); ++pos) {
    if (rng.bernoulli(swap_probability)) {
      const bool bit_a = a.get(pos);
      a.set(pos, b.get(pos));
      b.set(pos, bit_a);
    }
  }
}

void mutate(Genome& genome, double flip_probability, core::Rng& rng) {
  for (std::size_t pos = 0; pos < genome.size(); ++pos) {
    if (rng.bernoulli(flip_probability)) genome.flip(pos);
  }
}

}  // namespace vssga::ga
