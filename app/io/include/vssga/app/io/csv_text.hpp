#pragma once
/// Reading back the CSV files vssga itself writes (history, timing, results): plain fields
/// without quoting, one record per line. The MPI sweep splits its messages with it too.

#include <string>
#include <vector>

namespace vssga::app {

/// The fields of one line, split at `separator`; a trailing separator gives a last empty field.
[[nodiscard]] std::vector<std::string> split_fields(const std::string& line, char separator = ',');

/// The non-empty lines of `text`, without their line ends ("\n" or "\r\n").
[[nodiscard]] std::vector<std::string> lines_of(const std::string& text);

}  // namespace vssga::app
