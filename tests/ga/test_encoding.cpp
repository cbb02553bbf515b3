#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "ga_test_support.hpp"
#include "vssga/core/rng_streams.hpp"
#include "vssga/ga/encoding.hpp"

using namespace vssga::ga;

TEST_CASE("encode writes each gene's code most significant bit first at its offset") {
  // Unit steps ([0, 255] with 8 bits, [0, 65535] with 16), so the codes are the values.
  const SearchSpace space({{0.0, 255.0}, {0.0, 65535.0}}, {8, 16});
  const Genome g = encode(std::vector<double>{161.0, 32769.0}, space);
  CHECK(g.to_string() ==
        "10100001"
        "1000000000000001");
  CHECK(decode(g, space) == std::vector<double>{161.0, 32769.0});
}

TEST_CASE("encode maps the bounds to codes 0 and 2^bits - 1 in the gains layout") {
  const SearchSpace space = test::gains_space();
  std::vector<double> x = test::six_and_six(50.0, 1000.0);
  x[0] = 220.0;     // Kv_1 at its upper bound: positions 0..7 all ones
  x[11] = 35000.0;  // Kp_6 at its upper bound: positions 128..143 all ones
  const Genome g = encode(x, space);
  CHECK(g.to_string() == std::string(8, '1') + std::string(120, '0') + std::string(16, '1'));
  CHECK(decode(g, space) == x);
}

TEST_CASE("decode(encode(v)) == v bit for bit for every grid value") {
  const SearchSpace space({{50.0, 220.0}, {1000.0, 35000.0}, {1234.567, 21234.567}, {-3.7, 0.1}},
                          {8, 16, 16, 32});
  for (std::size_t gene = 0; gene < 3; ++gene) {
    CAPTURE(gene);
    bool exact = true;
    for (std::uint64_t code = 0; code <= space.max_code(gene); ++code) {
      const double v = decode_gene(code, gene, space);
      exact = exact && encode_gene(v, gene, space) == code &&
              std::bit_cast<std::uint64_t>(decode_gene(encode_gene(v, gene, space), gene, space)) ==
                  std::bit_cast<std::uint64_t>(v);
    }
    CHECK(exact);
  }
  // 32 bits: a sample of codes, the extremes included.
  vssga::core::Rng rng(99);
  bool exact = true;
  for (int k = 0; k < 100'000; ++k) {
    const std::uint64_t code = k == 0   ? 0
                               : k == 1 ? space.max_code(3)
                                        : rng.uniform_index(space.max_code(3) + 1);
    exact = exact && encode_gene(decode_gene(code, 3, space), 3, space) == code;
  }
  CHECK(exact);
  CHECK(decode_gene(space.max_code(3), 3, space) == 0.1);
  CHECK(decode_gene(0, 3, space) == -3.7);
}

TEST_CASE("|decode(encode(x)) - clamp(x)| <= step / 2, inside and outside the space") {
  const SearchSpace space = test::gains_space();
  vssga::core::Rng rng(7);
  double worst_ratio = 0.0;
  for (int k = 0; k < 20'000; ++k) {
    std::vector<double> x(12);
    for (std::size_t i = 0; i < 12; ++i) {
      const Interval in = space.interval(i);
      x[i] = rng.uniform(in.lo - 0.2 * in.width(), in.hi + 0.2 * in.width());
    }
    const std::vector<double> back = decode(encode(x, space), space);
    const std::vector<double> clamped = space.clamp(x);
    for (std::size_t i = 0; i < 12; ++i) {
      worst_ratio = std::max(worst_ratio, std::fabs(back[i] - clamped[i]) / space.step(i));
    }
  }
  CHECK(worst_ratio <= 0.5 + 1e-9);
  CHECK(worst_ratio > 0.45);  // the bound is tight: the test would notice a coarser grid
}

TEST_CASE("decoded values always lie inside the current space") {
  const SearchSpace original = test::gains_space();
  const SearchSpace narrowed = SearchSpace::narrowed_around(
      test::six_and_six(77.7, 3333.3), test::six_and_six(50.0, 10000.0), original);
  vssga::core::Rng rng(11);
  bool inside = true;
  for (int k = 0; k < 5000; ++k) {
    Genome g(144);
    for (std::size_t p = 0; p < 144; ++p) g.set(p, rng.bernoulli(0.5));
    inside =
        inside && original.contains(decode(g, original)) && narrowed.contains(decode(g, narrowed));
  }
  // The all-ones genome decodes to the upper bounds exactly.
  Genome ones(144);
  for (std::size_t p = 0; p < 144; ++p) ones.set(p, true);
  std::vector<double> highs;
  for (const Interval& in : narrowed.intervals()) highs.push_back(in.hi);
  CHECK(inside);
  CHECK(decode(ones, narrowed) == highs);
}

TEST_CASE("encode and decode reject mismatched sizes and NaN") {
  const SearchSpace space = test::gains_space();
  CHECK_THROWS_AS((void)encode(std::vector<double>(11, 100.0), space), std::invalid_argument);
  std::vector<double> x = test::six_and_six(100.0, 2000.0);
  x[4] = NAN;
  CHECK_THROWS_WITH_AS((void)encode(x, space), "encode: gene 4 is NaN", std::invalid_argument);
  CHECK_THROWS_AS((void)decode(Genome(143), space), std::invalid_argument);
}
