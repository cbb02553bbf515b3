#pragma once
/// Parsing one number from text: a command-line value, a CSV field, a list item. Locale
/// independent (std::from_chars), the whole text consumed, finite only.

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

/// The finite double written in `text`. Throws core::InputError naming `where` for an empty
/// text, trailing characters, NaN or infinity, and a value outside the range of a double
/// ("1.8e308 (out of the range of a double)").
[[nodiscard]] double parse_number(std::string_view text, std::string_view where);

}  // namespace vssga::app
