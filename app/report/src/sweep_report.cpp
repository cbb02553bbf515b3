#include "vssga/app/report/sweep_report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "vssga/app/io/csv_text.hpp"
#include "vssga/app/io/numbers.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/io/toml_schema.hpp"
#include "vssga/app/plot/plots.hpp"
#include "vssga/app/report/mann_whitney.hpp"
#include "vssga/app/report/quantiles.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

namespace fs = std::filesystem;
using core::InputError;

/// A CSV file as a header and rows of fields, every row checked for the header's width.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string path;

  [[nodiscard]] std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path, fmt::format("a column \"{}\"", name), "none");
    return static_cast<std::size_t>(it - header.begin());
  }
};

Table read_table(const fs::path& path) {
  Table table;
  table.path = path.string();
  const std::vector<std::string> lines =
      lines_of(read_text_file(path.string(), "DIR", kMaxRunFileBytes));
  if (lines.empty()) throw InputError(table.path, "a CSV header", "an empty file");
  table.header = split_fields(lines.front());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    table.rows.push_back(split_fields(lines[i]));
    if (table.rows.back().size() != table.header.size()) {
      throw InputError(fmt::format("{}:{}", table.path, i + 1),
                       fmt::format("{} fields", table.header.size()),
                       std::to_string(table.rows.back().size()));
    }
  }
  return table;
}

/// The [sweep] name of a sweep file (empty without one), read with the TOML parser: a
/// malformed file, or a name that is not a string, is refused naming the file.
std::string sweep_name_of(const fs::path& path) {
  if (!fs::exists(path)) return "";
  const toml::table file =
      parse_toml(read_text_file(path.string(), "DIR", kMaxInputFileBytes), path.string());
  const toml::node* sweep = file.get("sweep");
  if (sweep == nullptr) return "";
  const toml::table* table = sweep->as_table();
  if (table == nullptr)
    throw InputError(path.string() + ": sweep", "a table", toml_type_name(*sweep));
  const toml::node* name = table->get("name");
  if (name == nullptr) return "";
  const auto text = name->value<std::string>();
  if (!text) throw InputError(path.string() + ": sweep.name", "a string", toml_type_name(*name));
  std::string title = *text;
  for (char& c : title) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';  // one heading line
  }
  return title;
}

/// One finished run as the report needs it.
struct RunResult {
  std::string id;
  int case_number = 0;
  std::string seed;
  bool vss = false;
  double best_ev = 0;
  bool diverged = false;
  double generations_to_1pct = 0;
  double last_improvement = 0;
  std::vector<double> kv, kp;
  std::vector<double> best_ev_history;  // per generation
  /// Changes of search space to NARROWED (transitions.csv).
  int narrowings = 0;
};

/// Runs with the same values of every axis but seed and vss (one per case in the study).
struct Group {
  std::string label, slug;
  int case_number = 0;
  std::vector<const RunResult*> on, off;
};

std::string fmt_ev(double v) {
  return fmt::format("{:#.7g}", v);
}
std::string fmt_p(double p) {
  return p < 1e-4 ? fmt::format("{:.2e}", p) : fmt::format("{:.4f}", p);
}

std::string slug_of(const std::string& label) {
  std::string out;
  for (const char c : label) {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.')
      out += c;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "all" : out;
}

std::vector<double> values_of(const std::vector<const RunResult*>& runs, double RunResult::*field) {
  std::vector<double> out;
  for (const RunResult* r : runs) out.push_back(r->*field);
  return out;
}

/// "median [q1, q3]" of a sample, or "-" when empty.
std::string median_iqr(const std::vector<double>& v, bool integer) {
  if (v.empty()) return "-";
  const auto f = [integer](double x) { return integer ? fmt::format("{:.1f}", x) : fmt_ev(x); };
  return fmt::format("{} [{}, {}]", f(quantile(v, 0.5)), f(quantile(v, 0.25)),
                     f(quantile(v, 0.75)));
}

/// Convergence plot: median and inter-quartile band of best Ev per generation, both arms.
/// "case 1, integrator euler": the group a results row belongs to, from the values of its
/// grouping columns ("all runs" when there are none).
std::string group_label(const Table& results, std::size_t row,
                        const std::vector<std::size_t>& group_columns) {
  std::vector<std::string> parts;
  for (const std::size_t c : group_columns) {
    parts.push_back(results.header[c] == "case"
                        ? fmt::format("case {}", results.rows[row][c])
                        : fmt::format("{} {}", results.header[c], results.rows[row][c]));
  }
  return parts.empty() ? "all runs" : fmt::format("{}", fmt::join(parts, ", "));
}

/// " median q1 q3" of the best-so-far Ev at generation index k over `runs` (" NaN NaN NaN"
/// when no run reached it), widening [lo, hi] to the band: one row cell of a convergence plot.
void append_median_band(std::string& data, const std::vector<const RunResult*>& runs, std::size_t k,
                        double& lo, double& hi) {
  std::vector<double> at;
  for (const RunResult* r : runs) {
    if (k < r->best_ev_history.size()) at.push_back(r->best_ev_history[k]);
  }
  if (at.empty()) {
    data += " NaN NaN NaN";
    return;
  }
  const double q1 = quantile(at, 0.25), q3 = quantile(at, 0.75);
  lo = std::min(lo, q1);
  hi = std::max(hi, q3);
  data += fmt::format(" {} {} {}", quantile(at, 0.5), q1, q3);
}

void convergence_plot(const fs::path& plots, const Group& g, const PlotOptions& plot_options) {
  std::size_t generations = 0;
  for (const auto* arm : {&g.on, &g.off}) {
    for (const RunResult* r : *arm) generations = std::max(generations, r->best_ev_history.size());
  }
  std::string data = "# generation on_median on_q1 on_q3 off_median off_q1 off_q3 (NaN: no run)\n";
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < generations; ++k) {
    data += std::to_string(k);
    for (const auto* arm : {&g.on, &g.off}) {
      append_median_band(data, *arm, k, lo, hi);
    }
    data += '\n';
  }
  const std::string name = g.slug + "_convergence";
  core::write_file_atomically(plots / (name + ".dat"), data);
  const double margin = std::max(1e-12, (hi - lo) * 0.05);
  // Relative to plots, gnuplot's working directory: no path of the user's enters the script.
  const std::string file = gnuplot_file(name + ".dat");
  render_plot(
      plots, name,
      fmt::format(
          "set title {}\nset xlabel 'generation'\nset ylabel 'best Ev'\nset grid\n"
          "set yrange [{}:{}]\nset key top right\nset style fill transparent solid 0.25 noborder\n"
          "plot {} using 1:3:4 with filledcurves lc rgb '#cc0000' title 'VSS on: IQR', "
          "'' using 1:2 with lines lw 2 lc rgb '#cc0000' title 'VSS on: median', "
          "'' using 1:6:7 with filledcurves lc rgb '#0033cc' title 'VSS off: IQR', "
          "'' using 1:5 with lines lw 2 dt 2 lc rgb '#0033cc' title 'VSS off: median'",
          gnuplot_text(fmt::format("{}: best Ev against generation (median and inter-quartile "
                                   "band, {} runs VSS on, {} off)",
                                   g.label, g.on.size(), g.off.size())),
          lo - margin, hi + margin, file),
      plot_options);
}

/// Distribution plot: final best Ev (left) and generations to 1% (right), one column of
/// points per arm with its box (median and quartiles).
void distribution_plot(const fs::path& plots, const Group& g, const PlotOptions& plot_options) {
  // Two data blocks (gnuplot "index" 0: VSS on, 1: VSS off), one line per run.
  std::string data =
      "# offset final_best_ev generations_to_1pct run_id; block 0: VSS on, block 1: VSS off\n";
  for (int arm = 0; arm < 2; ++arm) {
    const auto& runs = arm == 0 ? g.on : g.off;
    if (arm == 1) data += "\n\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      // Deterministic spread of the points around the arm's position so equal values show.
      const double offset = runs.size() > 1 ? -0.15 + 0.3 * static_cast<double>(i) /
                                                          static_cast<double>(runs.size() - 1)
                                            : 0;
      data += fmt::format("{} {} {} {}\n", offset, runs[i]->best_ev, runs[i]->generations_to_1pct,
                          runs[i]->id);
    }
    if (runs.empty()) data += "0 NaN NaN none\n";
  }
  // Blocks 2 (final best Ev) and 3 (generations to 1%): x min q1 median q3 max per arm, drawn as
  // candlesticks (gnuplot's own boxplot style drops the boxes of such small samples).
  for (double RunResult::*field : {&RunResult::best_ev, &RunResult::generations_to_1pct}) {
    data += "\n\n";
    for (int arm = 0; arm < 2; ++arm) {
      const std::vector<double> v = values_of(arm == 0 ? g.on : g.off, field);
      if (v.empty()) {
        data += fmt::format("{} NaN NaN NaN NaN NaN\n", arm + 1);
        continue;
      }
      data += fmt::format("{} {} {} {} {} {}\n", arm + 1, quantile(v, 0), quantile(v, 0.25),
                          quantile(v, 0.5), quantile(v, 0.75), quantile(v, 1));
    }
  }
  const std::string name = g.slug + "_distributions";
  core::write_file_atomically(plots / (name + ".dat"), data);
  // Relative to plots, gnuplot's working directory: no path of the user's enters the script.
  const std::string file = gnuplot_file(name + ".dat");
  const auto panel = [&file](const char* title, const char* ylabel, int column, int stats) {
    return fmt::format(
        "set title {0}\nset ylabel {1}\n"
        "plot {2} index {4} using 1:3:2:6:5 with candlesticks whiskerbars lc rgb '#555555', "
        "{2} index {4} using 1:4:4:4:4 with candlesticks lw 2 lc rgb '#000000', "
        "{2} index 0 using (1 + $1):{3} with points pt 7 ps 1.3 lc rgb '#cc0000', "
        "{2} index 1 using (2 + $1):{3} with points pt 7 ps 1.3 lc rgb '#0033cc'\n",
        gnuplot_text(title), gnuplot_text(ylabel), file, column, stats);
  };
  render_plot(
      plots, name,
      fmt::format(
          "set multiplot layout 1,2 title {}\n"
          "set xrange [0.4:2.6]\nset xtics ('VSS on' 1, 'VSS off' 2)\nset grid ytics\n"
          "set style fill empty\nset boxwidth 0.5\nset offsets 0, 0, graph 0.05, graph 0.05\n"
          "unset key\n{}{}unset multiplot",
          gnuplot_text(fmt::format("{}: VSS on (red) against VSS off (blue), {} and {} runs",
                                   g.label, g.on.size(), g.off.size())),
          panel("final best Ev (box: quartiles, bar: median)", "best Ev", 2, 2),
          panel("generations to come within 1% of the final best", "generations", 3, 3)),
      plot_options);
}

struct Comparison {
  std::optional<MannWhitneyResult> ev, speed;
};

std::string test_row(const char* what, const std::vector<double>& on,
                     const std::vector<double>& off, const std::optional<MannWhitneyResult>& t,
                     bool integer) {
  if (!t)
    return fmt::format("| {} | {} | {} | - | - | - | - |\n", what, median_iqr(on, integer),
                       median_iqr(off, integer));
  return fmt::format("| {} | {} | {} | {} (U_on = {}, U_off = {}) | {} | {} | {:+.3f} / {:.3f} |\n",
                     what, median_iqr(on, integer), median_iqr(off, integer), fmt_p(t->p), t->u_x,
                     t->u_y, t->p_exact ? "exact" : "normal",
                     fmt::format("{} (z = {:+.3f})", fmt_p(t->p_normal), t->z), t->rank_biserial,
                     t->prob_x_less);
}

/// The columns of results.csv that the multi-arm report needs.
struct ResultColumns {
  std::size_t id, hash, seed, vss, case_number;
};

/// One arm of one group: its runs in run order.
struct Arm {
  std::string label;
  std::vector<const RunResult*> runs;
};

struct ArmGroup {
  std::string label, slug;
  std::vector<Arm> arms;  // in the order of the sweep's arm list
};

/// Convergence plot of every arm: median line and inter-quartile band of best Ev per generation.
void arms_convergence_plot(const fs::path& plots, const ArmGroup& g,
                           const PlotOptions& plot_options) {
  static constexpr const char* kColours[] = {"#0033cc", "#cc0000", "#009933", "#996600",
                                             "#9900cc", "#008b8b", "#555555", "#ff6600"};
  std::size_t generations = 0;
  for (const Arm& arm : g.arms) {
    for (const RunResult* r : arm.runs)
      generations = std::max(generations, r->best_ev_history.size());
  }
  std::string data = "# generation, then per arm: median q1 q3 (NaN: no run); arms:";
  for (const Arm& arm : g.arms) data += " [" + arm.label + "]";
  data += '\n';
  double lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < generations; ++k) {
    data += std::to_string(k);
    for (const Arm& arm : g.arms) {
      append_median_band(data, arm.runs, k, lo, hi);
    }
    data += '\n';
  }
  if (lo > hi) lo = hi = 0;
  const std::string name = g.slug + "_arms_convergence";
  core::write_file_atomically(plots / (name + ".dat"), data);
  const double margin = std::max(1e-12, (hi - lo) * 0.05);
  const std::string file = gnuplot_file(name + ".dat");
  std::string plot;
  for (std::size_t a = 0; a < g.arms.size(); ++a) {
    const char* colour = kColours[a % std::size(kColours)];
    const std::size_t c = 2 + 3 * a;
    plot += fmt::format("{}{} using 1:{}:{} with filledcurves lc rgb '{}' title {}, ",
                        a == 0 ? "" : "", a == 0 ? file : std::string("''"), c + 1, c + 2, colour,
                        gnuplot_text(g.arms[a].label + ": IQR"));
    plot += fmt::format(
        "'' using 1:{} with lines lw 2 dt {} lc rgb '{}' title {}", c, 1 + a % 4, colour,
        gnuplot_text(fmt::format("{}: median ({} runs)", g.arms[a].label, g.arms[a].runs.size())));
    if (a + 1 < g.arms.size()) plot += ", ";
  }
  render_plot(plots, name,
              fmt::format("set title {}\nset xlabel 'generation'\nset ylabel 'best Ev'\nset grid\n"
                          "set yrange [{}:{}]\nset key top right\n"
                          "set style fill transparent solid 0.2 noborder\nplot {}",
                          gnuplot_text(fmt::format("{}: best Ev against generation (median and "
                                                   "inter-quartile band per arm)",
                                                   g.label)),
                          lo - margin, hi + margin, plot),
              plot_options);
}

fs::path write_arms_report(const fs::path& dir, const Table& results,
                           const std::vector<RunResult>& runs, const ResultColumns& columns,
                           const std::string& sweep_name, const ReportArms& options,
                           const PlotOptions& plot_options) {
  // The arm axis: an axis column (between run_id and config_hash), not seed or case.
  std::vector<std::string> axis_names;
  for (std::size_t c = columns.id + 1; c < columns.hash; ++c) {
    if (c != columns.seed && c != columns.case_number) axis_names.push_back(results.header[c]);
  }
  const auto axis_it = std::find(axis_names.begin(), axis_names.end(), options.axis);
  if (axis_it == axis_names.end()) {
    throw InputError("--arms",
                     axis_names.empty()
                         ? std::string("an axis of the sweep (this one has none but seed and case)")
                         : fmt::format("an axis of the sweep: {}", fmt::join(axis_names, ", ")),
                     fmt::format("\"{}\"", options.axis));
  }
  const std::size_t c_axis = results.column(options.axis);
  std::vector<std::size_t> group_columns;
  for (std::size_t c = columns.id + 1; c < columns.hash; ++c) {
    if (c != columns.seed && c != columns.vss && c != c_axis) group_columns.push_back(c);
  }
  // Rows and runs correspond one to one, in the same order (write_report built them so).
  const auto arm_of = [&](std::size_t i) {
    if (!runs[i].vss) return std::string("VSS off");
    if (options.axis == "vss") return std::string("VSS on");
    return fmt::format("{} {}", options.axis, results.rows[i][c_axis]);
  };
  std::vector<std::string> arm_labels;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string label = arm_of(i);
    if (std::find(arm_labels.begin(), arm_labels.end(), label) == arm_labels.end())
      arm_labels.push_back(label);
  }
  std::string reference = options.reference;
  if (reference.empty()) {
    reference = std::find(arm_labels.begin(), arm_labels.end(), "VSS off") != arm_labels.end()
                    ? "VSS off"
                    : arm_labels.front();
  }
  std::size_t reference_index = arm_labels.size();
  for (std::size_t a = 0; a < arm_labels.size(); ++a) {
    // The bare value also names an arm: --reference recentred for "vss_space recentred".
    if (arm_labels[a] == reference || arm_labels[a] == options.axis + " " + reference)
      reference_index = a;
  }
  if (reference_index == arm_labels.size()) {
    throw InputError("--reference",
                     fmt::format("an arm of the sweep: {}", fmt::join(arm_labels, ", ")),
                     fmt::format("\"{}\"", reference));
  }
  reference = arm_labels[reference_index];
  // The reference arm first, then the others in run order.
  std::rotate(arm_labels.begin(), arm_labels.begin() + static_cast<std::ptrdiff_t>(reference_index),
              arm_labels.begin() + static_cast<std::ptrdiff_t>(reference_index) + 1);

  std::vector<ArmGroup> groups;
  std::map<std::string, std::size_t> group_of;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string label = group_label(results, i, group_columns);
    auto [it, inserted] = group_of.emplace(label, groups.size());
    if (inserted) {
      ArmGroup g{label, slug_of(label), {}};
      for (const std::string& a : arm_labels) g.arms.push_back(Arm{a, {}});
      groups.push_back(std::move(g));
    }
    const std::string arm = arm_of(i);
    for (Arm& a : groups[it->second].arms) {
      if (a.label == arm) a.runs.push_back(&runs[i]);
    }
  }

  const fs::path plots = dir / "plots";
  fs::create_directories(plots);
  std::string md = fmt::format("# {}\n\n", sweep_name.empty() ? "vssga sweep report" : sweep_name);
  md += fmt::format(
      "{} finished runs, {} arms by `{}` (the runs with vss = false are the arm \"VSS off\"), "
      "{} group(s): the runs with the same values of every axis but seed, vss and {}. "
      "Reference arm: **{}**. Written by `vssga report --arms {}` {}.\n\n",
      runs.size(), arm_labels.size(), options.axis, groups.size(), options.axis, reference,
      options.axis, VSSGA_VERSION_STRING);
  md +=
      "Lower is better for both measures. p: two-sided Mann-Whitney U test of the arm against the "
      "reference (exact permutation p for small samples); p_Holm: Holm-corrected over the "
      "comparisons of one group and measure; r: rank-biserial correlation, positive when the arm "
      "tends to be lower (better) than the reference.\n\n";

  // Summary: per group and arm, the two medians and the corrected tests.
  md +=
      "## Summary\n\n| group | arm | runs | final best Ev: median [q1, q3] | p | p_Holm | r | "
      "generations to 1%: median [q1, q3] | p | p_Holm | r |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string sections;
  for (const ArmGroup& g : groups) {
    arms_convergence_plot(plots, g, plot_options);
    const Arm& ref = g.arms.front();
    struct Test {
      std::optional<MannWhitneyResult> ev, speed;
    };
    std::vector<Test> tests(g.arms.size());
    std::vector<double> p_ev, p_speed;
    std::vector<std::size_t> tested;
    for (std::size_t a = 1; a < g.arms.size(); ++a) {
      if (g.arms[a].runs.empty() || ref.runs.empty()) continue;
      tests[a].ev = mann_whitney_u(values_of(g.arms[a].runs, &RunResult::best_ev),
                                   values_of(ref.runs, &RunResult::best_ev));
      tests[a].speed = mann_whitney_u(values_of(g.arms[a].runs, &RunResult::generations_to_1pct),
                                      values_of(ref.runs, &RunResult::generations_to_1pct));
      p_ev.push_back(tests[a].ev->p);
      p_speed.push_back(tests[a].speed->p);
      tested.push_back(a);
    }
    const std::vector<double> holm_ev = holm_adjusted(p_ev), holm_speed = holm_adjusted(p_speed);
    std::vector<std::optional<double>> h_ev(g.arms.size()), h_speed(g.arms.size());
    for (std::size_t k = 0; k < tested.size(); ++k) {
      h_ev[tested[k]] = holm_ev[k];
      h_speed[tested[k]] = holm_speed[k];
    }
    sections += fmt::format(
        "\n## {}\n\n![best Ev against generation, every arm](plots/{}_arms_convergence.png)\n\n",
        g.label, g.slug);
    sections +=
        "| arm | runs | measure | median [q1, q3] | U (arm, reference) | p | p method | p_Holm | "
        "r / P(arm < reference) |\n|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t a = 0; a < g.arms.size(); ++a) {
      const Arm& arm = g.arms[a];
      const std::string label = a == 0 ? arm.label + " (reference)" : arm.label;
      const std::vector<double> ev = values_of(arm.runs, &RunResult::best_ev);
      const std::vector<double> speed = values_of(arm.runs, &RunResult::generations_to_1pct);
      const auto cell_p = [](const std::optional<MannWhitneyResult>& t) {
        return t ? fmt_p(t->p) : std::string("-");
      };
      const auto cell_h = [](const std::optional<double>& h) {
        return h ? fmt_p(*h) : std::string("-");
      };
      const auto cell_r = [](const std::optional<MannWhitneyResult>& t) {
        return t ? fmt::format("{:+.2f}", t->rank_biserial) : std::string("-");
      };
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", g.label,
                        label, arm.runs.size(), median_iqr(ev, false), cell_p(tests[a].ev),
                        cell_h(h_ev[a]), cell_r(tests[a].ev), median_iqr(speed, true),
                        cell_p(tests[a].speed), cell_h(h_speed[a]), cell_r(tests[a].speed));
      for (int m = 0; m < 2; ++m) {
        const std::optional<MannWhitneyResult>& t = m == 0 ? tests[a].ev : tests[a].speed;
        const std::optional<double>& h = m == 0 ? h_ev[a] : h_speed[a];
        sections += fmt::format(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", label, arm.runs.size(),
            m == 0 ? "final best Ev" : "generations to 1%", median_iqr(m == 0 ? ev : speed, m == 1),
            t ? fmt::format("{}, {}", t->u_x, t->u_y) : "-", t ? fmt_p(t->p) : "-",
            t ? (t->p_exact ? "exact" : "normal") : "-", h ? fmt_p(*h) : "-",
            t ? fmt::format("{:+.3f} / {:.3f}", t->rank_biserial, t->prob_x_less) : "-");
      }
    }
    sections +=
        "\n| run | seed | arm | final best Ev | generations to 1% | narrowings "
        "|\n|---|---|---|---|---|---|\n";
    for (const Arm& arm : g.arms) {
      for (const RunResult* r : arm.runs) {
        sections +=
            fmt::format("| {} | {} | {} | {}{} | {:.0f} | {} |\n", r->id, r->seed, arm.label,
                        fmt_ev(r->best_ev), r->diverged ? " (diverged)" : "",
                        r->generations_to_1pct, r->vss ? std::to_string(r->narrowings) : "-");
      }
    }
  }

  // Table 2 layout: one row per arm, the best Ev of each case over the arm's runs.
  std::vector<int> cases;
  for (const RunResult& r : runs) {
    if (std::find(cases.begin(), cases.end(), r.case_number) == cases.end())
      cases.push_back(r.case_number);
  }
  std::sort(cases.begin(), cases.end());
  md += "\n## Best Ev per case and arm over all runs (Table 2 layout)\n\n| arm |";
  for (const int c : cases) md += fmt::format(" case {} |", c);
  md += "\n|---|";
  for (std::size_t k = 0; k < cases.size(); ++k) md += "---|";
  md += '\n';
  for (const std::string& arm : arm_labels) {
    md += fmt::format("| {} |", arm);
    for (const int c : cases) {
      const RunResult* best = nullptr;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        if (runs[i].case_number != c || arm_of(i) != arm) continue;
        if (best == nullptr || runs[i].best_ev < best->best_ev) best = &runs[i];
      }
      md += best
                ? fmt::format(" {}{} |", fmt_ev(best->best_ev), best->diverged ? " (diverged)" : "")
                : std::string(" - |");
    }
    md += '\n';
  }
  md += sections;
  md +=
      "\n## Definitions\n\n"
      "- *final best Ev*: the best-so-far Ev after the last generation (`best_ev` in "
      "results.csv); *generations to 1%*: the first generation whose best-so-far Ev is within 1% "
      "of the run's final best.\n"
      "- *Mann-Whitney U*: two-sided, the arm (x) against the reference (y) as independent "
      "samples; exact permutation p when n_x + n_y <= 60, else the normal approximation with tie "
      "and continuity corrections. U (arm, reference) counts the pairs with the arm's value above "
      "the reference's, and the reverse (ties count 1/2).\n"
      "- *Holm*: step-down correction of the p-values of the arms against the reference, within "
      "one group and one measure (family-wise error rate).\n"
      "- *r*: P(arm < reference) - P(arm > reference) over all pairs of runs, positive when the "
      "arm tends to be better.\n";
  const fs::path report = dir / "report.md";
  core::write_file_atomically(report, md);
  return report;
}

}  // namespace

namespace {

fs::path write_report(const fs::path& dir, const PlotOptions& plot_options, const ReportArms* arms);

}  // namespace

namespace {

fs::path report_entry(const fs::path& dir, const ReportArms* arms, const PlotOptions& plot_options);

}  // namespace

fs::path write_sweep_report(const fs::path& dir, const PlotOptions& plot_options) {
  return report_entry(dir, nullptr, plot_options);
}

fs::path write_sweep_report(const fs::path& dir, const ReportArms& arms,
                            const PlotOptions& plot_options) {
  return report_entry(dir, &arms, plot_options);
}

namespace {

fs::path report_entry(const fs::path& dir, const ReportArms* arms,
                      const PlotOptions& plot_options) {
  try {
    return write_report(dir, plot_options, arms);
  } catch (const fs::filesystem_error& e) {
    // An environment fault (plots/ a file, a permission): exit 2 naming the path.
    throw InputError("DIR", "paths that can be read and written",
                     fmt::format("\"{}\" ({})", e.path1().string(), e.code().message()));
  } catch (const std::bad_alloc&) {
    throw InputError("memory", "enough memory for vssga report (ulimit -v?)",
                     "out of memory (std::bad_alloc)");
  }
}

}  // namespace

namespace {

fs::path write_report(const fs::path& dir, const PlotOptions& plot_options,
                      const ReportArms* arms) {
  const fs::path results_path = dir / layout::kResults;
  if (!fs::exists(results_path)) {
    throw InputError("DIR", "a sweep directory with results.csv (vssga sweep --out DIR)",
                     fmt::format("\"{}\"", dir.string()));
  }
  const Table results = read_table(results_path);
  const std::size_t c_id = results.column("run_id"), c_case = results.column("case"),
                    c_seed = results.column("seed"), c_vss = results.column("vss"),
                    c_hash = results.column("config_hash"), c_ev = results.column("best_ev"),
                    c_div = results.column("best_diverged"),
                    c_g1 = results.column("generations_to_1pct"),
                    c_last = results.column("last_improvement_generation");
  // The axis columns: between run_id and config_hash.
  std::vector<std::size_t> group_columns;
  for (std::size_t c = c_id + 1; c < c_hash; ++c) {
    if (c != c_seed && c != c_vss) group_columns.push_back(c);
  }
  const std::string sweep_name = sweep_name_of(dir / layout::kSweepFile);

  // Every field is checked, named by line and column: a boolean is exactly true or false (or
  // 0/1 for best_diverged), a number finite, and a run appears once.
  std::vector<RunResult> runs;
  runs.reserve(results.rows.size());
  std::map<std::string, std::size_t> line_of_id, line_of_index;
  const std::size_t c_index = results.column("run_index");
  for (std::size_t i = 0; i < results.rows.size(); ++i) {
    const auto& row = results.rows[i];
    const std::size_t line = i + 2;
    const auto where = [&](std::size_t column) {
      return fmt::format("{}:{} column {}", results.path, line, results.header[column]);
    };
    const auto number = [&](std::size_t column) {
      return parse_number(row[column], where(column));
    };
    const auto integer = [&](std::size_t column, double lo, double hi) {
      const double v = number(column);
      if (v != std::floor(v) || v < lo || v > hi) {
        throw InputError(where(column), fmt::format("an integer in {}..{}", lo, hi), row[column]);
      }
      return v;
    };
    const auto boolean = [&](std::size_t column, const char* yes, const char* no) {
      if (row[column] == yes) return true;
      if (row[column] == no) return false;
      throw InputError(where(column), fmt::format("{} or {}", yes, no),
                       fmt::format("\"{}\"", row[column]));
    };
    const auto once = [&](std::map<std::string, std::size_t>& seen, std::size_t column) {
      if (const auto [it, inserted] = seen.emplace(row[column], line); !inserted) {
        throw InputError(where(column), "one row per run",
                         fmt::format("\"{}\" again (line {} too)", row[column], it->second));
      }
    };
    (void)integer(c_index, 0, 1e9);
    once(line_of_index, c_index);
    once(line_of_id, c_id);
    RunResult r;
    r.id = row[c_id];
    if (r.id.empty() || r.id.find_first_of("/\\") != std::string::npos || r.id == "." ||
        r.id == "..") {
      throw InputError(where(c_id), "a run directory name under runs/",
                       fmt::format("\"{}\"", r.id));
    }
    r.case_number = static_cast<int>(integer(c_case, 1, 4));
    r.seed = row[c_seed];
    r.vss = boolean(c_vss, "true", "false");
    r.best_ev = number(c_ev);
    r.diverged = boolean(c_div, "1", "0");
    r.generations_to_1pct = number(c_g1);
    r.last_improvement = number(c_last);
    for (int k = 1; k <= 6; ++k) {
      r.kv.push_back(number(results.column(fmt::format("kv{}", k))));
      r.kp.push_back(number(results.column(fmt::format("kp{}", k))));
    }
    runs.push_back(std::move(r));
  }
  // Then each run's files: the whole results.csv is checked before any of them is read.
  for (RunResult& r : runs) {
    const Table history =
        read_table(layout::case_dir(dir / layout::kRuns / r.id, r.case_number) / layout::kHistory);
    const std::size_t c_best = history.column("best_ev");
    for (std::size_t h = 0; h < history.rows.size(); ++h) {
      r.best_ev_history.push_back(parse_number(
          history.rows[h][c_best], fmt::format("{}:{} column best_ev", history.path, h + 2)));
    }
    const fs::path transitions_path =
        layout::case_dir(dir / layout::kRuns / r.id, r.case_number) / layout::kTransitions;
    if (fs::exists(transitions_path)) {
      const Table transitions = read_table(transitions_path);
      const std::size_t c_to = transitions.column("to");
      for (const auto& t : transitions.rows) r.narrowings += t[c_to] == "narrowed";
    }
  }
  if (runs.empty()) throw InputError(results.path, "at least one finished run", "no rows");
  if (arms != nullptr) {
    return write_arms_report(dir, results, runs, {c_id, c_hash, c_seed, c_vss, c_case}, sweep_name,
                             *arms, plot_options);
  }

  // Groups in order of first appearance.
  std::vector<Group> groups;
  std::map<std::string, std::size_t> group_of;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string label = group_label(results, i, group_columns);
    auto [it, inserted] = group_of.emplace(label, groups.size());
    if (inserted) groups.push_back(Group{label, slug_of(label), runs[i].case_number, {}, {}});
    Group& g = groups[it->second];
    (runs[i].vss ? g.on : g.off).push_back(&runs[i]);
  }

  const fs::path plots = dir / "plots";
  fs::create_directories(plots);
  std::vector<Comparison> comparisons;
  for (const Group& g : groups) {
    convergence_plot(plots, g, plot_options);
    distribution_plot(plots, g, plot_options);
    Comparison c;
    if (!g.on.empty() && !g.off.empty()) {
      c.ev = mann_whitney_u(values_of(g.on, &RunResult::best_ev),
                            values_of(g.off, &RunResult::best_ev));
      c.speed = mann_whitney_u(values_of(g.on, &RunResult::generations_to_1pct),
                               values_of(g.off, &RunResult::generations_to_1pct));
    }
    comparisons.push_back(c);
  }

  std::string md = fmt::format("# {}\n\n", sweep_name.empty() ? "vssga sweep report" : sweep_name);
  md += fmt::format(
      "{} finished runs from `{}` ({} group(s): the runs with the same values of every axis but "
      "seed and vss). Written by `vssga report` {}.\n\n",
      runs.size(), results_path.filename().string(), groups.size(), VSSGA_VERSION_STRING);

  // Headline: per group, the medians and the two tests.
  md +=
      "## Summary: VSS on against VSS off\n\n"
      "Lower is better for both measures. p: two-sided Mann-Whitney U test (exact permutation p "
      "for small "
      "samples); r: rank-biserial correlation, positive when VSS on tends to be lower (better).\n\n"
      "| group | runs on / off | median final best Ev, on | off | p | r | median generations to "
      "1%, on | "
      "off | p | r |\n|---|---|---|---|---|---|---|---|---|---|\n";
  int ev_better = 0, ev_significant = 0, speed_better = 0, speed_significant = 0, tested = 0;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const Group& g = groups[i];
    const Comparison& c = comparisons[i];
    const auto med = [](const std::vector<const RunResult*>& r, double RunResult::*f,
                        bool integer) {
      if (r.empty()) return std::string("-");
      const double m = quantile(values_of(r, f), 0.5);
      return integer ? fmt::format("{:.1f}", m) : fmt_ev(m);
    };
    md += fmt::format(
        "| {} | {} / {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", g.label, g.on.size(),
        g.off.size(), med(g.on, &RunResult::best_ev, false), med(g.off, &RunResult::best_ev, false),
        c.ev ? fmt_p(c.ev->p) : "-", c.ev ? fmt::format("{:+.2f}", c.ev->rank_biserial) : "-",
        med(g.on, &RunResult::generations_to_1pct, true),
        med(g.off, &RunResult::generations_to_1pct, true), c.speed ? fmt_p(c.speed->p) : "-",
        c.speed ? fmt::format("{:+.2f}", c.speed->rank_biserial) : "-");
    if (c.ev) {
      ++tested;
      ev_better += c.ev->rank_biserial > 0;
      ev_significant += c.ev->rank_biserial > 0 && c.ev->p < 0.05;
      speed_better += c.speed->rank_biserial > 0;
      speed_significant += c.speed->rank_biserial > 0 && c.speed->p < 0.05;
    }
  }
  int narrowings = 0, narrowed_runs = 0, on_runs = 0;
  for (const RunResult& r : runs) {
    if (!r.vss) continue;
    ++on_runs;
    narrowings += r.narrowings;
    narrowed_runs += r.narrowings > 0;
  }
  md += fmt::format("\nThe search space narrowed {} time(s) in all, in {} of the {} VSS-on runs.",
                    narrowings, narrowed_runs, on_runs);
  if (on_runs > 0 && narrowed_runs == 0) {
    md +=
        " With no narrowing, a VSS-on run is the VSS-off run of the same seed, generation for "
        "generation.";
  }
  md += "\n";
  if (tested > 0) {
    md += fmt::format(
        "\nVSS on tended to a lower final best Ev in {} of {} groups ({} significant at p < 0.05), "
        "and reached 1% of its final best in fewer generations in {} of {} ({} significant).\n",
        ev_better, tested, ev_significant, speed_better, tested, speed_significant);
  }

  // Table 2 layout: the best Ev per case over all runs.
  md +=
      "\n## Best Ev per case over all runs (Table 2 layout)\n\n"
      "| case | best Ev, VSS on | best Ev, VSS off | best Ev | run | Kv_1..Kv_6 | Kp_1..Kp_6 |\n"
      "|---|---|---|---|---|---|---|\n";
  std::map<int, std::vector<const RunResult*>> by_case;
  for (const RunResult& r : runs) by_case[r.case_number].push_back(&r);
  for (const auto& [case_number, case_runs] : by_case) {
    // Not a capture of the structured binding itself: C++20 allows that, clang 14 does not.
    const std::vector<const RunResult*>& list = case_runs;
    const auto best_of =
        [&](int arm) -> const RunResult* {  // -1: any arm; ties: first in run order
      const RunResult* best = nullptr;
      for (const RunResult* r : list) {
        if (arm >= 0 && r->vss != (arm == 1)) continue;
        if (best == nullptr || r->best_ev < best->best_ev) best = r;
      }
      return best;
    };
    const RunResult* on = best_of(1);
    const RunResult* off = best_of(0);
    const RunResult* all = best_of(-1);
    std::vector<std::string> kv, kp;
    for (const double v : all->kv) kv.push_back(fmt::format("{:.1f}", v));
    for (const double v : all->kp) kp.push_back(fmt::format("{:.0f}", v));
    md += fmt::format("| {} | {} | {} | {}{} | {} | {} | {} |\n", case_number,
                      on ? fmt_ev(on->best_ev) : "-", off ? fmt_ev(off->best_ev) : "-",
                      fmt_ev(all->best_ev), all->diverged ? " (diverged)" : "", all->id,
                      fmt::join(kv, ", "), fmt::join(kp, ", "));
  }

  for (std::size_t i = 0; i < groups.size(); ++i) {
    const Group& g = groups[i];
    const Comparison& c = comparisons[i];
    md += fmt::format(
        "\n## {}\n\n![best Ev against generation](plots/{}_convergence.png)\n\n"
        "![final best Ev and generations to 1%](plots/{}_distributions.png)\n\n",
        g.label, g.slug, g.slug);
    md +=
        "| measure | VSS on: median [q1, q3] | VSS off: median [q1, q3] | p | p method | p, normal "
        "approximation | "
        "r / P(on < off) |\n|---|---|---|---|---|---|---|\n";
    md += test_row("final best Ev", values_of(g.on, &RunResult::best_ev),
                   values_of(g.off, &RunResult::best_ev), c.ev, false);
    md += test_row("generations to 1%", values_of(g.on, &RunResult::generations_to_1pct),
                   values_of(g.off, &RunResult::generations_to_1pct), c.speed, true);
    md += test_row(
        "generation of the last improvement", values_of(g.on, &RunResult::last_improvement),
        values_of(g.off, &RunResult::last_improvement),
        c.ev ? std::optional(mann_whitney_u(values_of(g.on, &RunResult::last_improvement),
                                            values_of(g.off, &RunResult::last_improvement)))
             : std::nullopt,
        true);
    md +=
        "\n| run | seed | VSS | final best Ev | generations to 1% | last improvement | narrowings "
        "|\n"
        "|---|---|---|---|---|---|---|\n";
    for (const auto* arm : {&g.on, &g.off}) {
      for (const RunResult* r : *arm) {
        md += fmt::format("| {} | {} | {} | {}{} | {:.0f} | {:.0f} | {} |\n", r->id, r->seed,
                          r->vss ? "on" : "off", fmt_ev(r->best_ev),
                          r->diverged ? " (diverged)" : "", r->generations_to_1pct,
                          r->last_improvement, r->vss ? std::to_string(r->narrowings) : "-");
      }
    }
  }

  md +=
      "\n## Definitions\n\n"
      "- *final best Ev*: the best-so-far Ev after the last generation (`best_ev` in "
      "results.csv).\n"
      "- *generations to 1%*: the first generation whose best-so-far Ev is within 1% of the run's "
      "final best, "
      "i.e. best(g) <= final + 0.01 |final| (generation 0 is the initial population).\n"
      "- *Mann-Whitney U*: two-sided test of VSS on (x) against VSS off (y) as independent "
      "samples; U_on counts "
      "the pairs with the VSS-on value above the VSS-off value (ties count 1/2). The p column is "
      "exact (the "
      "permutation distribution of the midrank sum, ties kept) when n_on + n_off <= 60, else the "
      "normal "
      "approximation with tie and continuity corrections, which is also shown.\n"
      "- *effect sizes*: r = P(on < off) - P(on > off) (rank-biserial correlation, in [-1, 1]) and "
      "P(on < off) + P(tie)/2 (common-language effect size), over all pairs of runs.\n"
      "- Runs with the same seed share the initial population (seeded streams), so the arms differ "
      "only from "
      "the first change of search space on; the tests still treat them as independent samples, "
      "which is "
      "conservative for paired data.\n";

  const fs::path report = dir / "report.md";
  core::write_file_atomically(report, md);
  return report;
}

}  // namespace

}  // namespace vssga::app
