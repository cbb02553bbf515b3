#pragma once
/// How messages and reports print a count with its noun, so that "1 run" and "4 runs" are
/// written one way everywhere.

#include <cstddef>
#include <string>
#include <string_view>

namespace vssga::app {

/// "1 arm", "2 arms": a count and its noun (`noun` singular, plural by a trailing "s").
[[nodiscard]] std::string count_of(std::size_t n, std::string_view noun);

}  // namespace vssga::app
