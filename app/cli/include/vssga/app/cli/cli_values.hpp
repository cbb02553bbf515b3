#pragma once
/// Parsing of command-line values that CLI11 does not type for us, with errors that name the
/// argument (core::InputError, exit status 2).

#include <string>
#include <string_view>
#include <vector>

#include "vssga/sim/controller.hpp"
#include "vssga/sim/types.hpp"

namespace vssga::app {

/// Parses "v1,v2,...": finite numbers separated by commas (spaces allowed).
/// Throws core::InputError naming `argument` for an empty item, a non-number, NaN or inf.
[[nodiscard]] std::vector<double> parse_number_list(std::string_view text,
                                                    std::string_view argument);

/// Exactly six numbers, e.g. for --q.
[[nodiscard]] sim::JointVector parse_joint_vector(std::string_view text, std::string_view argument);

/// One number (applied to all six axes) or six, e.g. for --kp.
[[nodiscard]] sim::JointVector parse_per_axis(std::string_view text, std::string_view argument);

/// The gains of --kp and --kv (parse_per_axis each), every one > 0; errors name the flag.
[[nodiscard]] sim::Gains parse_gains(std::string_view kp_text, std::string_view kv_text);

}  // namespace vssga::app
