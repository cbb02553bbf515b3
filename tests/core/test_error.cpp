// InputError messages stay one readable line whatever the user typed.
#include <doctest/doctest.h>

#include <string>

#include "vssga/core/error.hpp"

using vssga::core::InputError;

TEST_CASE("input error: the three parts read field: expected ..., found ...") {
  const InputError e("ga.population", "2..1000000", "0");
  CHECK(std::string(e.what()) == "ga.population: expected 2..1000000, found 0");
  CHECK(e.field() == "ga.population");
}

TEST_CASE("input error: control characters are escaped, so a message is one line") {
  const InputError e(std::string("sec\0x", 5), "a known section", "\"a\nb\tc\x1b[31m\"");
  CHECK(std::string(e.what()) ==
        "sec\\x00x: expected a known section, found \"a\\nb\\tc\\x1b[31m\"");
  CHECK(e.field() == "sec\\x00x");
  CHECK(std::string(InputError("line 1\nline 2").what()) == "line 1\\nline 2");
}

TEST_CASE("input error: a huge value is cut, never inside a UTF-8 character") {
  const InputError e("key", "something", std::string(100000, 'x'));
  const std::string message = e.what();
  CHECK(message ==
        "key: expected something, found " + std::string(300, 'x') + "... (99700 more bytes)");
  // 299 ASCII bytes, then a two-byte character that would straddle the cut.
  const InputError u("key", "something", std::string(299, 'a') + "\xc3\xa9" + "tail");
  CHECK(std::string(u.what()) ==
        "key: expected something, found " + std::string(299, 'a') + "... (6 more bytes)");
}

TEST_CASE("error: with_context keeps the field and prefixes the message") {
  const InputError error("ga.population", "an integer in 2..1000000", "1");
  const InputError in_case = error.with_context("case 2");
  CHECK(std::string(in_case.what()) ==
        "case 2: ga.population: expected an integer in 2..1000000, found 1");
  CHECK(in_case.field() == "ga.population");
}
