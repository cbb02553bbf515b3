#pragma once
/// Plots rendered by gnuplot (Debian gnuplot-nox) as PNG and SVG. Each image is written under
/// a temporary name and renamed, so a reader never sees half a file.

#include <filesystem>
#include <string>

namespace vssga::app {

/// Renders `plot_commands` (gnuplot commands after the terminal/output lines) into
/// `dir/<name>.png` and `dir/<name>.svg`. Returns false (and logs a warning) when gnuplot is
/// missing or fails; plots are a convenience, never a reason to lose a run's results.
bool render_plot(const std::filesystem::path& dir, const std::string& name,
                 const std::string& plot_commands);

/// Quotes a path for a gnuplot string literal.
[[nodiscard]] std::string gnuplot_quote(const std::filesystem::path& path);

}  // namespace vssga::app
