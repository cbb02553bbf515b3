#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "vssga/core/rng_streams.hpp"
#include "vssga/ga/operators.hpp"

using namespace vssga::ga;
using vssga::core::Rng;

namespace {

Genome all_ones(std::size_t n) {
  Genome g(n);
  for (std::size_t p = 0; p < n; ++p) g.set(p, true);
  return g;
}

}  // namespace

TEST_CASE("a size-2 tournament picks the better of a distinct pair with frequency 3/4") {
  const std::vector<double> costs{3.0, 1.0};
  Rng rng(2024);
  constexpr int kN = 100'000;
  int better = 0;
  for (int k = 0; k < kN; ++k) better += tournament_select(costs, 2, rng) == 1 ? 1 : 0;
  // sd of the frequency is 0.0014; a bound of 0.01 is 7 sd.
  CHECK_LT(std::fabs(static_cast<double>(better) / kN - 0.75), 0.01);
}

TEST_CASE("tournament ties go to the lower index, and size 1 is uniform selection") {
  const std::vector<double> tied{1.0, 1.0};
  Rng rng(5);
  constexpr int kN = 100'000;
  int first = 0;
  int uniform_first = 0;
  for (int k = 0; k < kN; ++k) {
    first += tournament_select(tied, 2, rng) == 0 ? 1 : 0;
    uniform_first += tournament_select(tied, 1, rng) == 0 ? 1 : 0;
  }
  CHECK_LT(std::fabs(static_cast<double>(first) / kN - 0.75), 0.01);
  CHECK_LT(std::fabs(static_cast<double>(uniform_first) / kN - 0.5), 0.01);
}

TEST_CASE("tournament_select rejects an empty population and size 0") {
  Rng rng(1);
  const std::vector<double> none;
  const std::vector<double> one{1.0};
  CHECK_THROWS_AS((void)tournament_select(none, 2, rng), std::invalid_argument);
  CHECK_THROWS_AS((void)tournament_select(one, 0, rng), std::invalid_argument);
}

TEST_CASE("uniform crossover swaps about half of the bits and keeps the pair complementary") {
  Rng rng(77);
  constexpr int kTrials = 2000;
  std::size_t swapped = 0;
  bool complementary = true;
  for (int k = 0; k < kTrials; ++k) {
    Genome a(144);
    Genome b = all_ones(144);
    uniform_crossover(a, b, 0.5, rng);
    swapped += a.count();
    for (std::size_t p = 0; p < 144; ++p) complementary = complementary && a.get(p) != b.get(p);
  }
  CHECK(complementary);  // a swap, never a copy
  const double fraction = static_cast<double>(swapped) / (144.0 * kTrials);
  CHECK_LT(std::fabs(fraction - 0.5), 0.01);  // sd 0.0009
}

TEST_CASE("uniform crossover with probability 0 or 1 keeps or exchanges the genomes") {
  Rng rng(3);
  const Genome zeros(100);
  const Genome ones = all_ones(100);
  Genome a = zeros;
  Genome b = ones;
  uniform_crossover(a, b, 0.0, rng);
  CHECK(a == zeros);
  CHECK(b == ones);
  uniform_crossover(a, b, 1.0, rng);
  CHECK(a == ones);
  CHECK(b == zeros);
  Genome short_one(99);
  CHECK_THROWS_AS(uniform_crossover(a, short_one, 0.5, rng), std::invalid_argument);
}

TEST_CASE("mutation flips bits at the configured rate of 1%") {
  Rng rng(4242);
  constexpr int kTrials = 10'000;
  std::size_t flips = 0;
  for (int k = 0; k < kTrials; ++k) {
    Genome g(144);
    mutate(g, 0.01, rng);
    flips += g.count();
  }
  const double rate = static_cast<double>(flips) / (144.0 * kTrials);
  CHECK_LT(std::fabs(rate - 0.01), 0.0005);  // sd 0.00008

  Genome untouched = all_ones(144);
  mutate(untouched, 0.0, rng);
  CHECK(untouched == all_ones(144));
}
