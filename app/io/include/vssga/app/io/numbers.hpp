#pragma once
/// Parsing one number from text: a command-line value, a CSV field, a list item. Locale
/// independent (std::from_chars), the whole text consumed, finite only. One rule everywhere:
/// decimal notation only (an optional sign, digits, for a real number a point and an
/// exponent); hexadecimal ("0x10", "0x1p3"), octal readings of a leading zero ("010" is ten)
/// and words other than inf and nan (which are read, then refused as not finite) are not
/// numbers.

#include <cstdint>
#include <string>
#include <string_view>

namespace vssga::app {

/// What a text holds, read as one number.
struct NumberText {
  enum class Kind { Finite, NotANumber, OutOfRange, NonFinite } kind;
  double value;  ///< set for Finite
};

/// Reads `text` as one number (a leading '+' allowed); never throws.
[[nodiscard]] NumberText read_number(std::string_view text) noexcept;

/// What a text holds, read as one integer.
struct IntegerText {
  enum class Kind { Integer, NotAnInteger, OutOfRange } kind;
  std::int64_t value;  ///< set for Integer
};

/// Reads `text` as one decimal integer (an optional '+' or '-', then digits only: "1e3" and
/// "2.0" are not integers); OutOfRange beyond the 64-bit range. Never throws.
[[nodiscard]] IntegerText read_integer(std::string_view text) noexcept;

/// The finite double written in `text`. Throws core::InputError naming `where` for an empty
/// text, trailing characters, NaN or infinity, and a value outside the range of a double
/// ("1.8e308 (out of the range of a double)").
[[nodiscard]] double parse_number(std::string_view text, std::string_view where);

}  // namespace vssga::app
