#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "ga_test_support.hpp"
#include "vssga/core/error.hpp"
#include "vssga/ga/search_space.hpp"

using namespace vssga::ga;
using vssga::core::InputError;

TEST_CASE("SearchSpace lays out the 144-bit gains chromosome and its steps") {
  const SearchSpace space = test::gains_space();
  CHECK(space.dimension() == 12);
  CHECK(space.total_bits() == 144);
  CHECK(space.offset(0) == 0);
  CHECK(space.offset(5) == 40);
  CHECK(space.offset(6) == 48);
  CHECK(space.offset(11) == 128);
  CHECK(space.max_code(0) == 255);
  CHECK(space.max_code(6) == 65535);
  CHECK(space.step(0) == 170.0 / 255.0);
  CHECK(space.step(6) == 34000.0 / 65535.0);
}

TEST_CASE("SearchSpace validation names the gene and the field") {
  CHECK_THROWS_WITH_AS(SearchSpace({{1.0, 2.0}, {3.0, 3.0}}, {8, 8}),
                       "genes[1].hi: expected a value greater than lo = 3, found 3", InputError);
  CHECK_THROWS_WITH_AS(SearchSpace({{NAN, 2.0}}, {8}),
                       "genes[0].lo: expected a finite number, found nan", InputError);
  CHECK_THROWS_WITH_AS(SearchSpace({{0.0, INFINITY}}, {8}),
                       "genes[0].hi: expected a finite number, found inf", InputError);
  CHECK_THROWS_WITH_AS(SearchSpace({{-1e308, 1e308}}, {8}),
                       "genes[0].hi: expected a finite width hi - lo, found inf", InputError);
  CHECK_THROWS_WITH_AS(SearchSpace({{0.0, 1.0}, {0.0, 1.0}}, {8, 0}),
                       "genes[1].bits: expected 1 to 32, found 0", InputError);
  CHECK_THROWS_WITH_AS(SearchSpace({{0.0, 1.0}}, {33}), "genes[0].bits: expected 1 to 32, found 33",
                       InputError);
  CHECK_THROWS_WITH_AS(SearchSpace({{0.0, 1.0}, {0.0, 1.0}}, {8}),
                       "bits: expected 2 entries (one per interval), found 1", InputError);
  CHECK_THROWS_WITH_AS(SearchSpace().validate("space."),
                       "space.genes: expected at least one gene, found none", InputError);
}

TEST_CASE("clamp and contains use the closed intervals") {
  const SearchSpace space({{0.0, 1.0}, {-5.0, 5.0}}, {4, 4});
  CHECK(space.clamp(std::vector<double>{2.0, -7.0}) == std::vector<double>{1.0, -5.0});
  CHECK(space.clamp(std::vector<double>{0.5, 5.0}) == std::vector<double>{0.5, 5.0});
  CHECK(space.contains(std::vector<double>{1.0, -5.0}));
  CHECK_FALSE(space.contains(std::vector<double>{1.0 + 1e-12, 0.0}));
  CHECK_FALSE(space.contains(std::vector<double>{0.5}));
}

TEST_CASE("narrowed_around centres intervals on the point, intersected with the original") {
  const SearchSpace original = test::gains_space();
  std::vector<double> center = test::six_and_six(100.0, 20000.0);
  center[0] = 200.0;     // Kv_1 + 50 exceeds 220: clipped
  center[6] = 5000.0;    // Kp_1 - 10000 below 1000: clipped
  center[11] = 35000.0;  // at the bound itself
  const SearchSpace narrowed =
      SearchSpace::narrowed_around(center, test::six_and_six(50.0, 10000.0), original);
  CHECK(narrowed.interval(0) == Interval{150.0, 220.0});
  CHECK(narrowed.interval(1) == Interval{50.0, 150.0});
  CHECK(narrowed.interval(6) == Interval{1000.0, 15000.0});
  CHECK(narrowed.interval(7) == Interval{10000.0, 30000.0});
  CHECK(narrowed.interval(11) == Interval{25000.0, 35000.0});
  CHECK(std::vector<int>(narrowed.bits().begin(), narrowed.bits().end()) ==
        std::vector<int>(original.bits().begin(), original.bits().end()));
  CHECK(narrowed.total_bits() == 144);
}

TEST_CASE("narrowed_around refuses a centre whose box misses the original interval") {
  const SearchSpace original({{0.0, 1.0}}, {8});
  CHECK_THROWS_WITH_AS((void)SearchSpace::narrowed_around(std::vector<double>{3.0},
                                                          std::vector<double>{1.0}, original),
                       "center[0]: expected a value whose interval +/- 1 overlaps [0, 1], found 3",
                       InputError);
}

TEST_CASE("SearchSpace and Interval print as bounds and bits") {
  const SearchSpace space({{50.0, 220.0}, {1000.0, 35000.5}}, {8, 16});
  CHECK(fmt::format("{}", space) == "{[50, 220]/8, [1000, 35000.5]/16}");
  CHECK(fmt::format("{}", Interval{-1.5, 2.0}) == "[-1.5, 2]");
}
