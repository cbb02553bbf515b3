#include <doctest/doctest.h>

#include "vssga/core/error.hpp"
#include "vssga/ga/genome.hpp"

using vssga::ga::Genome;

TEST_CASE("Genome get, set, flip and count address single positions") {
  Genome g(130);
  CHECK(g.size() == 130);
  CHECK(g.count() == 0);
  g.set(0, true);
  g.set(64, true);
  g.set(129, true);
  g.flip(5);
  g.flip(5);
  g.flip(70);
  CHECK(g.get(0));
  CHECK(g.get(64));
  CHECK(g.get(129));
  CHECK(g.get(70));
  CHECK_FALSE(g.get(5));
  CHECK(g.count() == 4);
  g.set(64, false);
  CHECK_FALSE(g.get(64));
  CHECK(g.count() == 3);
}

TEST_CASE("Genome storage keeps the bits past size() zero, so equality is by value") {
  Genome g(70);
  for (std::size_t p = 0; p < 70; ++p) g.set(p, true);
  CHECK(g.words()[0] == ~std::uint64_t{0});
  CHECK(g.words()[1] == (std::uint64_t{1} << 6) - 1);
  Genome h(70);
  CHECK(g != h);
  for (std::size_t p = 0; p < 70; ++p) h.flip(p);
  CHECK(g == h);
}

TEST_CASE("Genome read/write_unsigned put the most significant bit first") {
  Genome g(20);
  g.write_unsigned(3, 5, 0b10011);
  CHECK(g.to_string() == "00010011000000000000");
  CHECK(g.read_unsigned(3, 5) == 0b10011);
  CHECK(g.read_unsigned(2, 3) == 0b010);
}

TEST_CASE("Genome to_string and from_string are inverses and reject other characters") {
  const std::string bits = "1011000111010";
  CHECK(Genome::from_string(bits).to_string() == bits);
  CHECK_THROWS_WITH_AS((void)Genome::from_string("0102"),
                       "genome: expected only '0' and '1', found '2' at position 3",
                       vssga::core::InputError);
}
