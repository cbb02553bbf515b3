#include "vssga/ga/ga_config.hpp"

#include <cmath>

#include "vssga/core/error.hpp"

namespace vssga::ga {

using core::format_number;
using core::InputError;

void GaConfig::validate(std::string_view prefix) const {
  const auto name = [&](std::string_view field) { return fmt::format("{}{}", prefix, field); };
  const auto count = [](std::size_t n) { return fmt::format("{}", n); };

  if (population < 2 || population > kMaxPopulation) {
    throw InputError(name("population"), fmt::format("2 to {}", kMaxPopulation), count(population));
  }
  // At least two children per generation, otherwise selection has nothing to act on.
  if (elites + 1 >= population) {
    throw InputError(name("population"), fmt::format("more than elites + 1 (elites = {})", elites),
                     count(population));
  }
  if (tournament_size < 1 || tournament_size > population) {
    throw InputError(name("tournament_size"), fmt::format("1 to population ({})", population),
                     count(tournament_size));
  }
  const auto check_probability = [&](double p, std::string_view field) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw InputError(name(field), "a probability in [0, 1]", format_number(p));
    }
  };
  check_probability(crossover_probability, "crossover_probability");
  check_probability(swap_probability, "swap_probability");
  check_probability(mutation_probability, "mutation_probability");
  if (generations < 1 || generations > kMaxGenerations) {
    throw InputError(name("generations"), fmt::format("1 to {}", kMaxGenerations),
                     fmt::format("{}", generations));
  }

  space.validate(name("space."));
  const std::size_t dim = space.dimension();
  const auto check_size = [&](const std::vector<double>& values, std::string_view field) {
    if (values.size() != dim) {
      throw InputError(name(field), fmt::format("{} values (one per gene)", dim),
                       count(values.size()));
    }
  };
  check_size(initial_center, "initial_center");
  for (std::size_t i = 0; i < dim; ++i) {
    const Interval& in = space.interval(i);
    if (!(initial_center[i] >= in.lo && initial_center[i] <= in.hi)) {
      throw InputError(name(fmt::format("initial_center[{}]", i)), fmt::format("a value in {}", in),
                       format_number(initial_center[i]));
    }
  }
  check_size(initial_half_widths, "initial_half_widths");
  for (std::size_t i = 0; i < dim; ++i) {
    const double h = initial_half_widths[i];
    if (!(std::isfinite(h) && h >= 0.0)) {
      throw InputError(name(fmt::format("initial_half_widths[{}]", i)), "a finite value >= 0",
                       format_number(h));
    }
  }
  stagnation.validate(dim, name("stagnation."), space);
}

}  // namespace vssga::ga
