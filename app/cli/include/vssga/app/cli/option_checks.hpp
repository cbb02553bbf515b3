#pragma once
/// Checks of command-line values that CLI11 runs before a command starts, with the same
/// wording as the configuration fields they mirror ("--threads: expected an integer in
/// 0..1024, found 100000").

#include <CLI/CLI.hpp>

#include "vssga/app/io/integer_range.hpp"

namespace vssga::app {

/// Accepts the decimal integers of `range` (a negative value never wraps into an unsigned one).
[[nodiscard]] CLI::Validator in_range(IntegerRange range);

}  // namespace vssga::app
