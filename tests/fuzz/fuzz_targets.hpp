#pragma once
/// The fuzz targets: one function per parser of user input, built both into libFuzzer binaries
/// (fuzz_main.cpp, preset "fuzz") and into the test_fuzz suite, which replays the seed corpus
/// and every past crash (regressions/) in the normal build.
///
/// Contract of each target: it returns 0 for any input. Rejecting the input with
/// core::InputError (exit status 2 in vssga) is the expected outcome; any other exception, an
/// assertion, or a sanitizer report is a bug, and the target aborts so the fuzzer keeps it.

#include <cstddef>
#include <cstdint>

namespace vssga::fuzz {

/// parse_tune_config, then the TOML round trip: to_toml of the result parses to the same hash.
int tune_config(const std::uint8_t* data, std::size_t size);
/// robot_model_from_json, then kinematics, dynamics and inverse kinematics on the model.
int robot_file(const std::uint8_t* data, std::size_t size);
/// parse_checkpoint (input starting with {"checksum": a whole file; otherwise a state line
/// given a valid header, so the fuzzer gets past the checksum), then check_compatible and one
/// GA step on a cheap problem.
int checkpoint(const std::uint8_t* data, std::size_t size);
/// parse_number_list, parse_joint_vector and parse_per_axis.
int cli_values(const std::uint8_t* data, std::size_t size);

/// Aborts with a message: an outcome the contract above does not allow.
[[noreturn]] void fail(const char* target, const char* what);

}  // namespace vssga::fuzz
