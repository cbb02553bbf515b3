#pragma once
/// An inclusive range of integers that a setting must lie in, checked and described one way
/// wherever the setting arrives (configuration field, command-line flag, sweep axis).

#include <cstdint>
#include <string_view>

namespace vssga::app {

struct IntegerRange {
  std::int64_t lo, hi;

  [[nodiscard]] constexpr bool contains(std::int64_t value) const noexcept {
    return value >= lo && value <= hi;
  }
  /// Throws core::InputError(field, "an integer in lo..hi", value) when outside.
  void check(std::int64_t value, std::string_view field) const;
};

}  // namespace vssga::app
