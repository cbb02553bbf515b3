#include "vssga/app/io/numbers.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "vssga/core/error.hpp"

namespace vssga::app {

NumberText read_number(std::string_view text) noexcept {
  // from_chars takes no leading '+'; a user may write one.
  const std::string_view digits = !text.empty() && text.front() == '+' ? text.substr(1) : text;
  double value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) return {NumberText::Kind::OutOfRange, 0};
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size()) {
    return {NumberText::Kind::NotANumber, 0};
  }
  if (!std::isfinite(value)) return {NumberText::Kind::NonFinite, 0};
  return {NumberText::Kind::Finite, value};
}

IntegerText read_integer(std::string_view text) noexcept {
  const std::string_view digits = !text.empty() && text.front() == '+' ? text.substr(1) : text;
  // from_chars reads a '-' itself; a '+' followed by another sign is not a number.
  if (digits.empty() || digits.front() == '+' || (text.front() == '+' && digits.front() == '-')) {
    return {IntegerText::Kind::NotAnInteger, 0};
  }
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::invalid_argument || end != digits.data() + digits.size()) {
    return {IntegerText::Kind::NotAnInteger, 0};
  }
  if (error == std::errc::result_out_of_range) return {IntegerText::Kind::OutOfRange, 0};
  return {IntegerText::Kind::Integer, value};
}

double parse_number(std::string_view text, std::string_view where) {
  const NumberText number = read_number(text);
  switch (number.kind) {
    case NumberText::Kind::Finite:
      return number.value;
    case NumberText::Kind::OutOfRange:
      throw core::InputError(where, "a finite number",
                             fmt::format("{} (out of the range of a double)", text));
    case NumberText::Kind::NonFinite:
      throw core::InputError(where, "a finite number", fmt::format("{}", text));
    case NumberText::Kind::NotANumber:
      break;
  }
  throw core::InputError(where, "a number",
                         text.empty() ? std::string("an empty text") : fmt::format("\"{}\"", text));
}

}  // namespace vssga::app
