#include "vssga/app/report/arms_tables.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "vssga/app/report/case_orderings.hpp"
#include "vssga/app/report/convergence_measures.hpp"
#include "vssga/app/report/quantiles.hpp"
#include "vssga/app/report/report_text.hpp"

namespace vssga::app {
namespace {

/// The cases of the sweep, ascending.
std::vector<int> cases_of(const SweepResults& sweep) {
  std::vector<int> cases;
  for (const ReportedRun& r : sweep.runs) {
    if (std::find(cases.begin(), cases.end(), r.case_number) == cases.end())
      cases.push_back(r.case_number);
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

/// "| a | b |\n|---|---|\n": a Markdown table's head.
std::string table_head(const std::vector<std::string>& columns) {
  std::string head = "|", rule = "|";
  for (const std::string& c : columns) {
    head += " " + c + " |";
    rule += "---|";
  }
  return head + "\n" + rule + "\n";
}

}  // namespace

std::vector<std::optional<double>> median_evaluations_per_generation(const ArmGroup& group) {
  std::vector<std::optional<double>> out;
  for (const Arm& arm : group.arms) {
    std::vector<double> sizes;
    for (const ReportedRun* r : arm.runs) {
      if (const auto size = evaluations_per_generation(r->evaluations_so_far))
        sizes.push_back(*size);
    }
    out.push_back(sizes.empty() ? std::nullopt : std::optional(quantile(sizes, 0.5)));
  }
  return out;
}

bool generation_sizes_differ(const std::vector<std::optional<double>>& sizes) {
  double lo = 0, hi = 0;
  std::size_t n = 0;
  for (const std::optional<double>& s : sizes) {
    if (!s) continue;
    lo = n == 0 ? *s : std::min(lo, *s);
    hi = n == 0 ? *s : std::max(hi, *s);
    ++n;
  }
  if (n < 2) return false;
  return lo <= 0 ? hi > 0 : hi > kGenerationSizeTolerance * lo;
}

std::string generation_size_note(const ArmGroup& group) {
  const std::vector<std::optional<double>> sizes = median_evaluations_per_generation(group);
  std::vector<std::string> parts;
  for (std::size_t a = 0; a < group.arms.size(); ++a) {
    if (sizes[a])
      parts.push_back(fmt::format("{} {:.1f}", markdown_text(group.arms[a].label), *sizes[a]));
  }
  if (parts.empty()) return "";
  std::string note =
      fmt::format("Evaluations per generation after generation 0 (median over runs): {}.",
                  fmt::join(parts, ", "));
  if (parts.size() < 2) return note + "\n\n";  // nothing to compare
  if (generation_sizes_differ(sizes)) {
    note += fmt::format(
        " **The arms' generations differ in size** (by more than a factor {}), so a generation "
        "is no common unit of effort here: compare the arms by *evaluations to 1%* and the plot "
        "against evaluations; *generations to 1%* and the plot against generation are shown "
        "for completeness only.\n\n",
        kGenerationSizeTolerance);
  } else {
    note += fmt::format(
        " The arms' generations are of about one size (within a factor {}): generations and "
        "evaluations compare them alike.\n\n",
        kGenerationSizeTolerance);
  }
  return note;
}

std::string best_gains_table(const ArmGroup& group, const SweepResults& sweep,
                             const std::vector<RunGains>& gains) {
  std::string md = table_head(
      {"arm", "runs", "under-damped axes (of 6 x runs)", "runs with an under-damped axis",
       "runs with a gain outside the original space", "largest Kv_i / kv_max",
       "largest Kp_i / kp_max", "median over runs of max_i Kp_i / kp_max"});
  for (const Arm& arm : group.arms) {
    std::vector<RunGains> of_arm;
    for (const ReportedRun* r : arm.runs)
      of_arm.push_back(gains[static_cast<std::size_t>(r - sweep.runs.data())]);
    const BestGainsSummary s = summarise_best_gains(of_arm);
    if (s.runs == 0) {
      md += fmt::format("| {} | 0 | - | - | - | - | - | - |\n", markdown_text(arm.label));
      continue;
    }
    md += fmt::format(
        "| {} | {} | {} of {} ({:.1f}%) | {} of {} | {} of {} | {:.3f} | {:.3f} | {:.3f} |\n",
        markdown_text(arm.label), s.runs, s.underdamped_axes, 6 * s.runs,
        100.0 * static_cast<double>(s.underdamped_axes) / static_cast<double>(6 * s.runs),
        s.runs_underdamped, s.runs, s.runs_outside, s.runs, s.max_kv_ratio, s.max_kp_ratio,
        s.median_max_kp_ratio);
  }
  return md;
}

std::string best_ev_per_case_table(const SweepResults& sweep, const SweepArms& arms) {
  const std::vector<int> cases = cases_of(sweep);
  std::vector<std::string> columns = {"arm"};
  for (const int c : cases) columns.push_back(fmt::format("case {}", c));
  std::string md = table_head(columns);
  for (const std::string& arm : arms.labels) {
    md += fmt::format("| {} |", markdown_text(arm));
    for (const int c : cases) {
      const ReportedRun* best = nullptr;
      for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
        if (sweep.runs[i].case_number != c || arms.arm_of_run[i] != arm) continue;
        if (best == nullptr || sweep.runs[i].best_ev < best->best_ev) best = &sweep.runs[i];
      }
      md += best ? fmt::format(" {}{} |", format_ev(best->best_ev),
                               best->diverged ? " (diverged)" : "")
                 : std::string(" - |");
    }
    md += '\n';
  }
  return md;
}

std::string case_ordering_table(const SweepResults& sweep, const SweepArms& arms) {
  // The orderings the sweep's cases allow at all: a column each.
  std::map<int, double> present;
  for (const int c : cases_of(sweep)) present[c] = 0;
  const std::vector<CaseOrdering> columns = publication_orderings(present);
  if (columns.empty()) {
    return "The sweep has no two cases that the publication orders (case 1 < case 2, case 3 < "
           "case 4, case 1 < case 3, case 2 < case 4).\n";
  }
  std::vector<std::string> head = {"arm"};
  for (const CaseOrdering& o : columns)
    head.push_back(fmt::format("case {} < case {}", o.lower_case, o.higher_case));
  std::string md = table_head(head);
  for (const std::string& arm : arms.labels) {
    std::map<int, std::vector<double>> ev_by_case;
    for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
      if (arms.arm_of_run[i] == arm)
        ev_by_case[sweep.runs[i].case_number].push_back(sweep.runs[i].best_ev);
    }
    std::map<int, double> median_by_case;
    for (const auto& [case_number, ev] : ev_by_case)
      median_by_case[case_number] = quantile(ev, 0.5);
    const std::vector<CaseOrdering> held = publication_orderings(median_by_case);
    md += fmt::format("| {} |", markdown_text(arm));
    for (const CaseOrdering& column : columns) {
      const auto it = std::find_if(held.begin(), held.end(), [&column](const CaseOrdering& o) {
        return o.lower_case == column.lower_case && o.higher_case == column.higher_case;
      });
      if (it == held.end()) {
        md += " - |";
        continue;
      }
      md += it->holds ? fmt::format(" yes ({} < {}) |", format_ev(it->lower_median),
                                    format_ev(it->higher_median))
                      : fmt::format(" no ({} >= {}) |", format_ev(it->lower_median),
                                    format_ev(it->higher_median));
    }
    md += '\n';
  }
  return md;
}

}  // namespace vssga::app
