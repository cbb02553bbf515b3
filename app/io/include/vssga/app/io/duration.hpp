#pragma once
/// How progress lines and summaries print a duration.

#include <string>

namespace vssga::app {

/// "42s", "3m07s", "2h05m"; "?" for a negative, non-finite or absurd (> 10^8 s) estimate.
[[nodiscard]] std::string format_duration(double seconds);

}  // namespace vssga::app
