#include "vssga/app/report/arm_groups.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <set>

#include "vssga/app/report/report_text.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {

namespace {

bool has(const std::vector<std::string>& labels, const std::string& label) {
  return std::find(labels.begin(), labels.end(), label) != labels.end();
}

/// Whether results.csv column `name` is a setting of the optimiser: a [ga], [vss] or [gains]
/// key of the tune configuration (with the sweep's axis names for [vss]: vss_space,
/// vss_kv_half_width, vss_kp_half_width).
bool is_optimiser_setting(const std::string& name) {
  if (name == "vss_space" || name == "vss_kv_half_width" || name == "vss_kp_half_width")
    return true;
  for (const auto& [section, key] : tune_config_keys()) {
    if ((section == "ga" || section == "vss" || section == "gains") && key == name) return true;
  }
  return false;
}

}  // namespace

std::string default_reference(const std::string& axis, const std::vector<std::string>& labels) {
  // Issue 12: the baselines are compared with the VSS-GA, the method under study.
  if (axis == "algorithm" && has(labels, "algorithm vss-ga")) return "algorithm vss-ga";
  if (has(labels, "VSS off")) return "VSS off";
  return labels.front();
}

SweepArms split_into_arms(const SweepResults& sweep, const ReportArms& options) {
  using core::InputError;
  const CsvTable& results = sweep.results;
  // The arm axis: an axis column (between run_id and config_hash), not seed or case.
  std::vector<std::string> axis_names;
  for (std::size_t c = sweep.id_column + 1; c < sweep.hash_column; ++c) {
    if (c != sweep.seed_column && c != sweep.case_column) axis_names.push_back(results.header[c]);
  }
  if (!has(axis_names, options.axis)) {
    // seed and case are axes too, but never arms: the seeds are the samples of every arm, the
    // cases its groups. Say so, rather than list the other axes as if they were all.
    const std::string found = options.axis == "seed"   ? "\"seed\" (the samples of every arm)"
                              : options.axis == "case" ? "\"case\" (the groups of every arm)"
                                                       : fmt::format("\"{}\"", options.axis);
    throw InputError("--arms",
                     axis_names.empty()
                         ? std::string("an axis of the sweep other than seed and case (this one "
                                       "has no other)")
                         : fmt::format("an axis of the sweep other than seed and case: {}",
                                       fmt::join(axis_names, ", ")),
                     found);
  }
  // Arms are optimisers on one problem: an axis of the problem (objective, friction, plant,
  // path, scenarios...) would make the arms' Ev measure different things, so no test or target
  // could compare them. The default report already gives each of its values a group.
  if (options.axis != "vss" && options.axis != "arm" && !is_optimiser_setting(options.axis)) {
    throw InputError("--arms",
                     "an axis of the optimiser ([ga], [vss] or [gains] settings, vss or arm): "
                     "arms are compared on one problem",
                     fmt::format("\"{}\", a setting of the problem (vssga report without "
                                 "--arms gives each of its values a group)",
                                 options.axis));
  }
  const std::size_t c_axis = results.column(options.axis);
  SweepArms out;
  // Rows and runs correspond one to one, in the same order (read_sweep_results built them so).
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    std::string arm = !sweep.runs[i].vss ? std::string("VSS off")
                      : options.axis == "vss"
                          ? std::string("VSS on")
                          : fmt::format("{} {}", options.axis, results.rows[i][c_axis]);
    if (!has(out.labels, arm)) out.labels.push_back(arm);
    out.arm_of_run.push_back(std::move(arm));
  }
  // The groups: the same values of every axis but seed, vss, the arm axis and the axes that
  // only describe an arm (one value within every arm, several across arms: an explicit run's
  // algorithm or vss_space under --arms arm), which would otherwise put every arm in a group
  // of its own.
  const auto describes_an_arm = [&](std::size_t c) {
    // Only a setting of the optimiser may describe an arm; the problem's (case, scenarios,
    // plant, path, model error) always groups, so no test crosses two problems.
    if (!is_optimiser_setting(results.header[c])) return false;
    std::map<std::string, std::string> value_of_arm;
    std::set<std::string> values;
    for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
      const std::string& v = results.rows[i][c];
      values.insert(v);
      if (const auto [it, inserted] = value_of_arm.emplace(out.arm_of_run[i], v);
          !inserted && it->second != v)
        return false;
    }
    return values.size() > 1;
  };
  std::vector<std::size_t> group_columns;
  for (std::size_t c = sweep.id_column + 1; c < sweep.hash_column; ++c) {
    if (c != sweep.seed_column && c != sweep.vss_column && c != c_axis && !describes_an_arm(c))
      group_columns.push_back(c);
  }
  out.default_reference = options.reference.empty();
  const std::string reference =
      out.default_reference ? default_reference(options.axis, out.labels) : options.reference;
  std::size_t reference_index = out.labels.size();
  for (std::size_t a = 0; a < out.labels.size(); ++a) {
    // The bare value also names an arm: --reference recentred for "vss_space recentred".
    if (out.labels[a] == reference || out.labels[a] == options.axis + " " + reference)
      reference_index = a;
  }
  if (reference_index == out.labels.size()) {
    throw InputError("--reference",
                     fmt::format("an arm of the sweep: {}", fmt::join(out.labels, ", ")),
                     fmt::format("\"{}\"", reference));
  }
  // The reference arm first, then the others in run order.
  const auto at = out.labels.begin() + static_cast<std::ptrdiff_t>(reference_index);
  std::rotate(out.labels.begin(), at, at + 1);

  std::map<std::string, std::size_t> group_of;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const std::string label = group_label(results, i, group_columns);
    const auto [it, inserted] = group_of.emplace(label, out.groups.size());
    if (inserted) {
      ArmGroup g{label, slug_of(label), {}};
      for (const std::string& a : out.labels) g.arms.push_back(Arm{a, {}});
      out.groups.push_back(std::move(g));
    }
    for (Arm& a : out.groups[it->second].arms) {
      if (a.label == out.arm_of_run[i]) a.runs.push_back(&sweep.runs[i]);
    }
  }
  return out;
}

}  // namespace vssga::app
