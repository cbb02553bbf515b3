#include "vssga/app/io/numbers.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "vssga/core/error.hpp"

namespace vssga::app {

double parse_number(std::string_view text, std::string_view where) {
  if (text.empty()) throw core::InputError(where, "a number", "an empty text");
  // from_chars takes no leading '+'; a user may write one.
  const std::string_view digits = text.front() == '+' ? text.substr(1) : text;
  double value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    throw core::InputError(where, "a finite number",
                           fmt::format("{} (out of the range of a double)", text));
  }
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    throw core::InputError(where, "a number", fmt::format("\"{}\"", text));
  }
  if (!std::isfinite(value)) {
    throw core::InputError(where, "a finite number", fmt::format("{}", text));
  }
  return value;
}

}  // namespace vssga::app
