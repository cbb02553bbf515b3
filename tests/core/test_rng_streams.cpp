#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "vssga/core/rng_streams.hpp"

using vssga::core::Rng;
using vssga::core::RngStreams;

namespace {

std::vector<std::uint64_t> first_outputs(Rng rng, int n) {
  std::vector<std::uint64_t> out;
  for (int k = 0; k < n; ++k) out.push_back(rng.next_u64());
  return out;
}

}  // namespace

TEST_CASE("Rng matches an independent SplitMix64 and xoshiro256 starstar reference") {
  // Reference values from a separate Python implementation of the published algorithms; the
  // seeding of seed 0 gives SplitMix64's well-known first outputs 0xe220a8397b1dcdaf, ...
  Rng rng(0);
  CHECK(rng.next_u64() == 0x99ec5f36cb75f2b4ULL);
  CHECK(rng.next_u64() == 0xbf6e1f784956452aULL);
  CHECK(rng.next_u64() == 0x1a5f849d4933e6e0ULL);
}

TEST_CASE("stream keys are pinned (platform-independent derivation)") {
  Rng rng = RngStreams(42).stream(1, 2, 3);
  CHECK(rng.next_u64() == 0x59d0df740feee713ULL);
  CHECK(rng.next_u64() == 0xacec3b59a03203f6ULL);
  CHECK(rng.next_u64() == 0x7d9c387ee6ad8b43ULL);
}

TEST_CASE("the same key gives the same stream") {
  const RngStreams a(7);
  const RngStreams b(7);
  CHECK(first_outputs(a.stream(2, 5, 9), 1000) == first_outputs(b.stream(2, 5, 9), 1000));
}

TEST_CASE("different keys give different streams") {
  const RngStreams streams(7);
  const auto base = first_outputs(streams.stream(2, 5, 9), 4);
  CHECK(first_outputs(streams.stream(3, 5, 9), 4) != base);
  CHECK(first_outputs(streams.stream(2, 6, 9), 4) != base);
  CHECK(first_outputs(streams.stream(2, 5, 10), 4) != base);
  CHECK(first_outputs(RngStreams(8).stream(2, 5, 9), 4) != base);
  // Swapped key words must not coincide either.
  CHECK(first_outputs(streams.stream(5, 2, 9), 4) != first_outputs(streams.stream(2, 5, 9), 4));

  // No two of 4 x 16 x 64 neighbouring keys share even their first output.
  std::set<std::uint64_t> seen;
  int count = 0;
  for (std::uint64_t p = 0; p < 4; ++p) {
    for (std::uint64_t g = 0; g < 16; ++g) {
      for (std::uint64_t i = 0; i < 64; ++i) {
        seen.insert(streams.stream(p, g, i).next_u64());
        ++count;
      }
    }
  }
  CHECK(seen.size() == static_cast<std::size_t>(count));
}

TEST_CASE("uniform01 lies in the half-open unit interval with mean 1/2 and variance 1/12") {
  Rng rng = RngStreams(1).stream(0, 0, 0);
  constexpr int kN = 100'000;
  double sum = 0.0;
  double sum_sq = 0.0;
  bool in_range = true;
  for (int k = 0; k < kN; ++k) {
    const double u = rng.uniform01();
    in_range = in_range && u >= 0.0 && u < 1.0;
    sum += u;
    sum_sq += u * u;
  }
  CHECK(in_range);
  const double mean = sum / kN;
  const double variance = sum_sq / kN - mean * mean;
  CHECK_LT(std::fabs(mean - 0.5), 0.005);             // sd of the mean: 0.0009
  CHECK_LT(std::fabs(variance - 1.0 / 12.0), 0.002);  // sd about 0.0002
}

TEST_CASE("uniform(lo, hi) stays below hi and returns lo for an empty interval") {
  Rng rng = RngStreams(1).stream(0, 0, 1);
  bool in_range = true;
  for (int k = 0; k < 10'000; ++k) {
    const double v = rng.uniform(-3.0, 5.0);
    in_range = in_range && v >= -3.0 && v < 5.0;
  }
  CHECK(in_range);
  CHECK(rng.uniform(2.5, 2.5) == 2.5);
}

TEST_CASE("uniform_index is unbiased (chi-square, 9 degrees of freedom)") {
  Rng rng = RngStreams(3).stream(0, 0, 0);
  constexpr int kBins = 10;
  constexpr int kN = 100'000;
  std::vector<int> counts(kBins, 0);
  for (int k = 0; k < kN; ++k) ++counts[rng.uniform_index(kBins)];
  double chi2 = 0.0;
  const double expected = static_cast<double>(kN) / kBins;
  for (const int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  // P(chi2_9 > 40) is about 7e-6: a wide bound that a biased generator still fails.
  CHECK(chi2 < 40.0);
}

TEST_CASE("uniform_index handles n = 1 and the rejection path of a huge n") {
  Rng rng = RngStreams(3).stream(0, 0, 1);
  bool zero = true;
  for (int k = 0; k < 100; ++k) zero = zero && rng.uniform_index(1) == 0;
  CHECK(zero);
  // n = 2^63 + 1 rejects about half of the raw draws; the results must still be below n and
  // fall into both halves of [0, n).
  const std::uint64_t n = (std::uint64_t{1} << 63) + 1;
  int upper = 0;
  bool below = true;
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t v = rng.uniform_index(n);
    below = below && v < n;
    upper += v >= (std::uint64_t{1} << 62) ? 1 : 0;
  }
  CHECK(below);
  CHECK(upper > 400);
  CHECK(upper < 600);
}

TEST_CASE("bernoulli(p) has frequency p and is exact at 0 and 1") {
  Rng rng = RngStreams(5).stream(0, 0, 0);
  constexpr int kN = 100'000;
  int hits = 0;
  int never = 0;
  int always = 0;
  for (int k = 0; k < kN; ++k) {
    hits += rng.bernoulli(0.3) ? 1 : 0;
    never += rng.bernoulli(0.0) ? 1 : 0;
    always += rng.bernoulli(1.0) ? 1 : 0;
  }
  CHECK_LT(std::fabs(static_cast<double>(hits) / kN - 0.3), 0.01);  // sd 0.0014
  CHECK(never == 0);
  CHECK(always == kN);
}

TEST_CASE("standard_normal has mean 0, variance 1 and normal tails, the same for the same key") {
  vssga::core::Rng rng(2026);
  constexpr int kDraws = 200000;
  double sum = 0, squares = 0;
  int beyond_two = 0, beyond_three = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.standard_normal();
    REQUIRE(std::isfinite(x));
    sum += x;
    squares += x * x;
    beyond_two += std::abs(x) > 2;
    beyond_three += std::abs(x) > 3;
  }
  const double mean = sum / kDraws;
  const double variance = squares / kDraws - mean * mean;
  CHECK(std::abs(mean) < 0.01);           // 4.5 standard errors
  CHECK(std::abs(variance - 1) < 0.015);  // about 5 standard errors
  // P(|X| > 2) = 0.0455, P(|X| > 3) = 0.0027 for a standard normal.
  CHECK(std::abs(beyond_two / double(kDraws) - 0.0455) < 0.003);
  CHECK(std::abs(beyond_three / double(kDraws) - 0.0027) < 0.0006);
  vssga::core::Rng a(7), b(7);
  for (int i = 0; i < 100; ++i) CHECK(a.standard_normal() == b.standard_normal());
}
