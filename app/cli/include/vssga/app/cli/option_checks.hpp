#pragma once
/// Checks of command-line values that CLI11 runs before a command starts, with the same
/// wording as the configuration fields they mirror ("--threads: expected an integer in
/// 0..1024, found 100000"). Every numeric option goes through them (check_every_number), so
/// that one rule reads every number a user types (io/numbers.hpp: decimal only) and every
/// refusal quotes the text as typed, never a value CLI11 made of it ("inf", a clamped
/// 9223372036854775807, "Could not convert").

#include <CLI/CLI.hpp>
#include <string>

#include "vssga/app/io/integer_range.hpp"

namespace vssga::app {

/// The name the checks below give their CLI::Validator, by which check_every_number knows an
/// option that has one. Attach them with Option::transform, not check: check() hands a
/// validator a copy of the text, so CLI11 would still convert what was typed ("010" as octal).
inline constexpr const char* kNumberCheckName = "vssga-number";

/// Accepts the decimal integers of `range` (a negative value never wraps into an unsigned one).
/// The text is rewritten in plain decimal before CLI11 converts it, which would otherwise read
/// "010" as octal 8 and "0x10" as 16.
[[nodiscard]] CLI::Validator in_range(IntegerRange range);

/// Accepts finite decimal numbers in [lo, hi]: "expected <what> in lo..hi, found <text>". The
/// text is rewritten as the shortest decimal of the value read, so CLI11's conversion (which
/// takes hexadecimal) sees exactly that value.
[[nodiscard]] CLI::Validator number_in(double lo, double hi, const std::string& what);

/// Gives every option of `app` and its subcommands that takes a number (CLI11's types INT,
/// UINT and FLOAT) and has no check above the generic one: an int for INT and UINT (the type
/// of every integer option without a range of its own), a finite number for FLOAT. Called
/// once all commands are registered.
void check_every_number(CLI::App& app);

}  // namespace vssga::app
