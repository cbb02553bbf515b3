#pragma once
/// Parsing one number from text: a command-line value, a CSV field, a list item. Locale
/// independent (std::from_chars), the whole text consumed, finite only.

#include <string>
#include <string_view>

namespace vssga::app {

/// The finite double written in `text`. Throws core::InputError naming `where` for an empty
/// text, trailing characters, NaN or infinity, and a value outside the range of a double
/// ("1.8e308 (out of the range of a double)").
[[nodiscard]] double parse_number(std::string_view text, std::string_view where);

}  // namespace vssga::app
