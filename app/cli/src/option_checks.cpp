#include "vssga/app/cli/option_checks.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstdint>

namespace vssga::app {

CLI::Validator in_range(IntegerRange range) {
  return CLI::Validator(
      [range](const std::string& text) {
        std::int64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error == std::errc() && end == text.data() + text.size() && range.contains(value)) {
          return std::string();
        }
        return fmt::format("expected an integer in {}..{}, found {}", range.lo, range.hi, text);
      },
      fmt::format("{}..{}", range.lo, range.hi));
}

}  // namespace vssga::app
