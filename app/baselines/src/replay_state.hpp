#pragma once
// What a pagmo case saves in its checkpoint besides the GA state (TuningCase::saved_state),
// and its parsing: the algorithm, pagmo's version, the evolve calls, a hash of the points and
// every cost handed to pagmo (private to the baselines room; PagmoCase says why a replay).

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vssga::app::pagmo_adapter {

/// What a checkpoint holds of a case besides its GA state (TuningCase::saved_state): a JSON
/// object, the costs as one string of 16-hex-digit bit patterns.
inline constexpr const char* kSavedFormat = "vssga-pagmo-replay-1";

/// The costs as one string of 16-hex-digit IEEE bit patterns (exact, and compact).
std::string hex_of_costs(std::span<const double> costs);

/// The inverse of hex_of_costs; std::invalid_argument names the field and what is wrong
/// (a length that is no multiple of 16, a non-hex digit, a non-finite cost).
std::vector<double> costs_of_hex(std::string_view text);

/// The saved part of a checkpoint, parsed; every field checked for its type.
struct SavedRun {
  std::string algorithm, pagmo_version, points_hash;
  std::size_t evolve_calls = 0;
  std::vector<double> costs;
};

/// Parses the saved state; std::invalid_argument names the first field that is missing or of
/// the wrong type.
SavedRun parse_saved_run(std::string_view text);

}  // namespace vssga::app::pagmo_adapter
