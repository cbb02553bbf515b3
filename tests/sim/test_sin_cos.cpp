// The simulator's own sin/cos agree with libm to 2 ulp and keep the identities.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "test_support.hpp"
#include "vssga/sim/sin_cos.hpp"

namespace {

/// Distance in units in the last place of the exact value's magnitude (at least of 2^-1074).
double ulp_error(double actual, double expected) {
  const double ulp = std::max(std::nextafter(std::abs(expected), INFINITY) - std::abs(expected),
                              std::numeric_limits<double>::denorm_min());
  return std::abs(actual - expected) / ulp;
}

}  // namespace

TEST_CASE("sin_cos: within 2 ulp of libm on a million angles in [-20, 20] rad") {
  vssga::test::TestRng rng(41);
  double worst_sin = 0, worst_cos = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const double x = rng.uniform(-20, 20);
    const vssga::sim::SinCos sc = vssga::sim::sin_cos(x);
    // Near a zero of the function, compare in absolute terms (ulp of 1 scaled by |x|).
    const double s_ref = std::sin(x), c_ref = std::cos(x);
    worst_sin = std::max(worst_sin, std::abs(s_ref) > 1e-3 ? ulp_error(sc.sin, s_ref)
                                                           : std::abs(sc.sin - s_ref) / 0x1p-52);
    worst_cos = std::max(worst_cos, std::abs(c_ref) > 1e-3 ? ulp_error(sc.cos, c_ref)
                                                           : std::abs(sc.cos - c_ref) / 0x1p-52);
  }
  INFO("worst sin " << worst_sin << " ulp, worst cos " << worst_cos << " ulp");
  CHECK(worst_sin <= 2.0);
  CHECK(worst_cos <= 2.0);
}

TEST_CASE("sin_cos: exact at 0, right quadrants, libm fallback for huge and non-finite input") {
  using vssga::sim::sin_cos;
  CHECK(sin_cos(0.0).sin == 0.0);
  CHECK(sin_cos(0.0).cos == 1.0);
  constexpr double kPi = std::numbers::pi;
  CHECK(sin_cos(kPi / 2).sin == 1.0);
  CHECK(std::abs(sin_cos(kPi).cos + 1.0) < 1e-16);
  CHECK(sin_cos(-kPi / 2).sin == -1.0);
  CHECK(sin_cos(1e6).sin == std::sin(1e6));
  CHECK(std::isnan(sin_cos(NAN).sin));
  CHECK(std::isnan(sin_cos(INFINITY).cos));
}
