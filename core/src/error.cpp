#include "vssga/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace vssga::core {
namespace {

/// User text inside a message (a key, a value, a path, a parser's excerpt) can hold anything:
/// newlines, NUL, escape sequences, megabytes. The message must stay one readable line, so
/// control characters are escaped and the text is cut at `limit` bytes.
std::string one_line(std::string_view text, std::size_t limit) {
  std::string out;
  out.reserve(std::min(text.size(), limit) + 16);
  std::size_t i = 0;
  for (; i < text.size() && out.size() < limit; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    switch (c) {
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += fmt::format("\\x{:02x}", c);
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  // Never cut inside a UTF-8 sequence: back up over continuation bytes already copied.
  while (i < text.size() && i > 0 && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80 &&
         !out.empty() && (static_cast<unsigned char>(out.back()) & 0x80) != 0) {
    out.pop_back();
    --i;
  }
  if (i < text.size()) out += fmt::format("... ({} more bytes)", text.size() - i);
  return out;
}

}  // namespace

InputError::InputError(std::string_view field, std::string_view expected, std::string_view found)
    : std::runtime_error(fmt::format("{}: expected {}, found {}", one_line(field, 200),
                                     one_line(expected, 400), one_line(found, 300))),
      field_(one_line(field, 200)) {}

InputError::InputError(const std::string& message) : std::runtime_error(one_line(message, 2000)) {}

InputError InputError::with_context(std::string_view context) const {
  InputError copy(fmt::format("{}: {}", context, what()));
  copy.field_ = field_;
  return copy;
}

std::string format_number(double value) {
  return fmt::format("{}", value);
}

}  // namespace vssga::core
