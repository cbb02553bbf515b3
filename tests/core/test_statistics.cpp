#include <doctest/doctest.h>

#include <stdexcept>
#include <vector>

#include "vssga/core/statistics.hpp"

using namespace vssga::core;

TEST_CASE("mean and median of odd and even samples") {
  const std::vector<double> odd{5.0, 1.0, 3.0};
  const std::vector<double> even{4.0, 1.0, 3.0, 10.0};
  CHECK(mean(odd) == 3.0);
  CHECK(median(odd) == 3.0);
  CHECK(mean(even) == 4.5);
  CHECK(median(even) == 3.5);
}

TEST_CASE("summarize gives min, max, mean and median") {
  const std::vector<double> values{2.0, -1.0, 7.0, 4.0, 3.0};
  const Summary s = summarize(values);
  CHECK(s.min == -1.0);
  CHECK(s.max == 7.0);
  CHECK(s.mean == 3.0);
  CHECK(s.median == 3.0);
}

TEST_CASE("statistics of an empty sample throw") {
  const std::vector<double> empty;
  CHECK_THROWS_AS((void)mean(empty), std::invalid_argument);
  CHECK_THROWS_AS((void)median(empty), std::invalid_argument);
  CHECK_THROWS_AS((void)summarize(empty), std::invalid_argument);
}
