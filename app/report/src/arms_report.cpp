#include "vssga/app/report/arms_report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vssga/app/report/convergence_data.hpp"
#include "vssga/app/report/mann_whitney.hpp"
#include "vssga/app/report/report_text.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

namespace fs = std::filesystem;
using core::InputError;

/// One arm of one group: its runs in run order.
struct Arm {
  std::string label;
  std::vector<const ReportedRun*> runs;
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
    for (const ReportedRun* r : arm.runs)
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

}  // namespace

fs::path write_arms_report(const fs::path& dir, const SweepResults& sweep,
                           const ReportArms& options, const PlotOptions& plot_options) {
  const CsvTable& results = sweep.results;
  const std::vector<ReportedRun>& runs = sweep.runs;
  const std::string& sweep_name = sweep.sweep_name;
  // The arm axis: an axis column (between run_id and config_hash), not seed or case.
  std::vector<std::string> axis_names;
  for (std::size_t c = sweep.id_column + 1; c < sweep.hash_column; ++c) {
    if (c != sweep.seed_column && c != sweep.case_column) axis_names.push_back(results.header[c]);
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
  for (std::size_t c = sweep.id_column + 1; c < sweep.hash_column; ++c) {
    if (c != sweep.seed_column && c != sweep.vss_column && c != c_axis) group_columns.push_back(c);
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
      tests[a].ev = mann_whitney_u(values_of(g.arms[a].runs, &ReportedRun::best_ev),
                                   values_of(ref.runs, &ReportedRun::best_ev));
      tests[a].speed = mann_whitney_u(values_of(g.arms[a].runs, &ReportedRun::generations_to_1pct),
                                      values_of(ref.runs, &ReportedRun::generations_to_1pct));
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
      const std::vector<double> ev = values_of(arm.runs, &ReportedRun::best_ev);
      const std::vector<double> speed = values_of(arm.runs, &ReportedRun::generations_to_1pct);
      const auto cell_p = [](const std::optional<MannWhitneyResult>& t) {
        return t ? format_p(t->p) : std::string("-");
      };
      const auto cell_h = [](const std::optional<double>& h) {
        return h ? format_p(*h) : std::string("-");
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
            t ? fmt::format("{}, {}", t->u_x, t->u_y) : "-", t ? format_p(t->p) : "-",
            t ? (t->p_exact ? "exact" : "normal") : "-", h ? format_p(*h) : "-",
            t ? fmt::format("{:+.3f} / {:.3f}", t->rank_biserial, t->prob_x_less) : "-");
      }
    }
    sections +=
        "\n| run | seed | arm | final best Ev | generations to 1% | narrowings "
        "|\n|---|---|---|---|---|---|\n";
    for (const Arm& arm : g.arms) {
      for (const ReportedRun* r : arm.runs) {
        sections +=
            fmt::format("| {} | {} | {} | {}{} | {:.0f} | {} |\n", r->id, r->seed, arm.label,
                        format_ev(r->best_ev), r->diverged ? " (diverged)" : "",
                        r->generations_to_1pct, r->vss ? std::to_string(r->narrowings) : "-");
      }
    }
  }

  // Table 2 layout: one row per arm, the best Ev of each case over the arm's runs.
  std::vector<int> cases;
  for (const ReportedRun& r : runs) {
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
      const ReportedRun* best = nullptr;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        if (runs[i].case_number != c || arm_of(i) != arm) continue;
        if (best == nullptr || runs[i].best_ev < best->best_ev) best = &runs[i];
      }
      md += best ? fmt::format(" {}{} |", format_ev(best->best_ev),
                               best->diverged ? " (diverged)" : "")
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

}  // namespace vssga::app
