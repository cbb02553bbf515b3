#pragma once
/// How the sweep reports write numbers, samples and group names, so that the two-arm and the
/// many-arm report print them one way.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "vssga/app/io/count_text.hpp"  // count_of
#include "vssga/app/report/report_input.hpp"

namespace vssga::app {

/// An Ev with 7 significant digits, trailing zeros kept ("0.01234500").
[[nodiscard]] std::string format_ev(double ev);

/// A p-value: 4 decimals, or 3 significant digits in exponent form below 1e-4.
[[nodiscard]] std::string format_p(double p);

/// "median [q1, q3]" of a sample (one decimal when `integer`, else format_ev), "-" when empty.
[[nodiscard]] std::string median_iqr(const std::vector<double>& values, bool integer);

/// A file-name stem from a group label: letters, digits and '.' kept, every other run of
/// characters one '_' ("case 1, integrator euler" -> "case_1_integrator_euler"); "all" when
/// nothing is left.
[[nodiscard]] std::string slug_of(const std::string& label);

/// "case 1, integrator euler": the group that row `row` of results.csv belongs to, from the
/// values of its grouping columns ("all runs" when there are none).
[[nodiscard]] std::string group_label(const CsvTable& results, std::size_t row,
                                      const std::vector<std::size_t>& group_columns);

/// `text` with every control character (a line break among them) a space: a user's name or
/// path kept to one line of the report.
[[nodiscard]] std::string controls_as_spaces(std::string text);

/// `text` (a user's: a sweep name, an axis value, a run id, a path) as Markdown that shows it
/// as it is and does nothing else: every character that Markdown or its HTML could read as
/// markup (\ ` * _ [ ] < > ! | # & ~ $) backslash-escaped, control characters as spaces, the
/// invisible characters that reorder or hide text (bidi overrides and isolates such as U+202E,
/// zero-width characters, U+FEFF) and bytes that are not UTF-8 as U+FFFD. The one helper for
/// every user text that reaches report.md; never inside a code span, where a backslash shows.
[[nodiscard]] std::string markdown_text(std::string_view text);

/// For merged sweeps (`vssga report --with`), the paragraph that names the directories and
/// their runs; "" for one sweep. The paths go through markdown_text.
[[nodiscard]] std::string sources_paragraph(const SweepResults& sweep);

}  // namespace vssga::app
