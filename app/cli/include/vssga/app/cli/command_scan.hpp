#pragma once
#include <CLI/CLI.hpp>

namespace vssga::app {
/// `vssga scan`: Ev over a grid of gains around a base gain set (landscape_scan.hpp), as CSV and
/// a heat map.
void register_scan_command(CLI::App& app);
}  // namespace vssga::app
