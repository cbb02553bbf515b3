#pragma once
/// Plots rendered by gnuplot (Debian gnuplot-nox) as PNG and SVG.
///
/// No user string reaches gnuplot's interpreter as code. gnuplot runs with its working directory
/// set to the plot's directory, and its script names files only by vssga-chosen relative names
/// (gnuplot_file: [A-Za-z0-9._-]), so an output path of any bytes works exactly, wherever it is.
/// Free text (titles, labels) goes through gnuplot_text, which leaves nothing gnuplot would
/// substitute or execute. Each image is written under a temporary name
/// (".<name>.<ext>.vssga-tmp-<pid>", core::temporary_name_for), checked for its end marker,
/// fsynced and renamed: complete or absent. gnuplot runs under a time limit and is killed when a
/// stop is requested; its own output (stdout and stderr) is captured, never printed as it is.

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>

#include "vssga/app/io/stop_token.hpp"

namespace vssga::app {

/// How long one gnuplot may run, and when to give up early.
struct PlotOptions {
  /// Polled while gnuplot runs (every few ms): a stop kills it and the plot is not rendered.
  StopToken stop;
  /// Wall-clock limit of one gnuplot run; past it gnuplot (and its process group) is killed.
  /// Zero: kDefaultPlotTimeLimit, or the whole seconds of the environment variable
  /// VSSGA_GNUPLOT_TIMEOUT_S when set (1..3600; for tests and very slow machines).
  std::chrono::milliseconds time_limit{0};
};

/// 60 s: a plot of vssga's takes well under a second.
inline constexpr std::chrono::seconds kDefaultPlotTimeLimit{60};

/// Renders `plot_commands` (gnuplot commands after the terminal/output lines) into
/// `dir/<name>.png` and `dir/<name>.svg`. `plot_commands` must name files only through
/// gnuplot_file (relative to `dir`) and text only through gnuplot_text. Returns false, after one
/// warning on stderr naming the plot and the cause (gnuplot missing, failed, timed out, stopped,
/// or its output incomplete), when a plot is not rendered; plots are a convenience, never a
/// reason to lose a run's results. Nothing else in `dir` is touched. Skips gnuplot (returning
/// false, without a warning) when a stop has already been requested.
/// Throws std::invalid_argument when `name` is not a vssga-chosen file name (a bug).
bool render_plot(const std::filesystem::path& dir, const std::string& name,
                 const std::string& plot_commands, const PlotOptions& options = {});

/// A file in the plot's directory as a gnuplot string literal: `name` must be a plain file name
/// of [A-Za-z0-9._-] chosen by vssga (never a user's path). Throws std::invalid_argument
/// otherwise (a bug).
[[nodiscard]] std::string gnuplot_file(std::string_view name);

/// `text` as a gnuplot single-quoted string literal that gnuplot prints as it is and never
/// executes: quotes doubled; control characters (a newline would end the command) and
/// backquotes (gnuplot substitutes a command's output for `...`, even inside quotes) replaced by
/// '?'. Bytes from 0x80 (UTF-8) are kept.
[[nodiscard]] std::string gnuplot_text(std::string_view text);

}  // namespace vssga::app
