#include <doctest/doctest.h>

#include <cmath>

#include "ga_test_support.hpp"
#include "vssga/core/error.hpp"
#include "vssga/ga/ga_config.hpp"

using namespace vssga::ga;
using vssga::core::InputError;

TEST_CASE("GaConfig defaults are the publication's Table 1") {
  const GaConfig config;
  CHECK(config.population == 100);
  CHECK(config.elites == 6);
  CHECK(config.tournament_size == 2);
  CHECK(config.crossover_probability == 0.875);
  CHECK(config.swap_probability == 0.5);
  CHECK(config.mutation_probability == 0.01);
  CHECK(config.generations == 200);
  CHECK(config.stagnation.enabled);
  CHECK(config.stagnation.window_generations == 10);
  CHECK(config.stagnation.narrowed_generations == 10);
  CHECK(config.stagnation.relative_tolerance == 0.0);
}

TEST_CASE("GaConfig::validate accepts a complete configuration") {
  CHECK_NOTHROW(test::small_config().validate());
}

TEST_CASE("GaConfig::validate names the field, the allowed range and the value") {
  GaConfig c = test::small_config();

  c.population = 1;
  CHECK_THROWS_WITH_AS(c.validate(), "population: expected 2 to 1000000, found 1", InputError);
  c.population = 2'000'000;
  CHECK_THROWS_WITH_AS(c.validate("ga."), "ga.population: expected 2 to 1000000, found 2000000",
                       InputError);
  c = test::small_config();
  c.population = 4;  // elites = 3
  CHECK_THROWS_WITH_AS(
      c.validate(), "population: expected more than elites + 1 (elites = 3), found 4", InputError);
  c.population = 5;
  CHECK_NOTHROW(c.validate());

  c = test::small_config();
  c.tournament_size = 0;
  CHECK_THROWS_WITH_AS(c.validate(), "tournament_size: expected 1 to population (20), found 0",
                       InputError);
  c = test::small_config();
  c.crossover_probability = 1.5;
  CHECK_THROWS_WITH_AS(c.validate(),
                       "crossover_probability: expected a probability in [0, 1], found 1.5",
                       InputError);
  c = test::small_config();
  c.swap_probability = -0.1;
  CHECK_THROWS_WITH_AS(
      c.validate(), "swap_probability: expected a probability in [0, 1], found -0.1", InputError);
  c = test::small_config();
  c.mutation_probability = NAN;
  CHECK_THROWS_WITH_AS(c.validate(),
                       "mutation_probability: expected a probability in [0, 1], found nan",
                       InputError);
  c = test::small_config();
  c.generations = 0;
  CHECK_THROWS_WITH_AS(c.validate(), "generations: expected 1 to 10000000, found 0", InputError);
  c.generations = 20'000'000;
  CHECK_THROWS_WITH_AS(c.validate(), "generations: expected 1 to 10000000, found 20000000",
                       InputError);

  c = test::small_config();
  c.space = SearchSpace();
  CHECK_THROWS_WITH_AS(c.validate(), "space.genes: expected at least one gene, found none",
                       InputError);

  c = test::small_config();
  c.initial_center.pop_back();
  CHECK_THROWS_WITH_AS(c.validate(), "initial_center: expected 12 values (one per gene), found 11",
                       InputError);
  c = test::small_config();
  c.initial_center[7] = 40000.0;
  CHECK_THROWS_WITH_AS(c.validate(),
                       "initial_center[7]: expected a value in [1000, 35000], found 40000",
                       InputError);
  c = test::small_config();
  c.initial_half_widths = {};
  CHECK_THROWS_WITH_AS(
      c.validate(), "initial_half_widths: expected 12 values (one per gene), found 0", InputError);
  c = test::small_config();
  c.initial_half_widths[2] = -1.0;
  CHECK_THROWS_WITH_AS(
      c.validate(), "initial_half_widths[2]: expected a finite value >= 0, found -1", InputError);

  c = test::small_config();
  c.stagnation.half_widths[11] = INFINITY;
  CHECK_THROWS_WITH_AS(c.validate(),
                       "stagnation.half_widths[11]: expected a finite value > 0, found inf",
                       InputError);
  c = test::small_config();
  c.stagnation.window_generations = 0;
  CHECK_THROWS_WITH_AS(c.validate("ga."),
                       "ga.stagnation.window_generations: expected 1 to 10000000, found 0",
                       InputError);
}
