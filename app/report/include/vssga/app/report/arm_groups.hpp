#pragma once
/// How the many-arm report divides a sweep's runs: into arms by the values of one axis (the
/// runs with vss = false one more arm, "VSS off"), and into groups by every other axis but
/// seed and vss.

#include <string>
#include <vector>

#include "vssga/app/report/report_input.hpp"
#include "vssga/app/report/sweep_report.hpp"

namespace vssga::app {

/// One arm of one group: its runs in run order.
struct Arm {
  std::string label;
  std::vector<const ReportedRun*> runs;
};

/// Runs with the same values of every axis but seed, vss and the arm axis (usually a case).
struct ArmGroup {
  std::string label, slug;
  /// Every arm of the sweep, in the order of SweepArms::labels; an arm may have no run here.
  std::vector<Arm> arms;
};

/// A sweep divided into arms and groups.
struct SweepArms {
  /// The arms: the reference first, then the others in the order of their first run.
  std::vector<std::string> labels;
  /// The arm of each run (sweep.runs[i]), one of labels.
  std::vector<std::string> arm_of_run;
  /// The groups in the order of their first run.
  std::vector<ArmGroup> groups;
  /// Whether the reference is the default (no --reference given).
  bool default_reference = true;
};

/// The arm the others are tested against when --reference is not given: with --arms
/// algorithm the VSS-GA ("algorithm vss-ga", VSS on) when the sweep has it; else "VSS off"
/// when there is one; else the first of `labels` (arms in run order).
[[nodiscard]] std::string default_reference(const std::string& axis,
                                            const std::vector<std::string>& labels);

/// Divides `sweep` as `arms` asks ("VSS on" is the arm of vss = true with --arms vss, "<axis>
/// <value>" otherwise). `arms.reference` names an arm by its label or by the bare value
/// ("confined" for "vss_space confined"). Throws core::InputError("--arms", "an axis of the
/// sweep: <the axes but seed and case>", ...) for an axis the sweep lacks, and
/// ("--reference", "an arm of the sweep: <the arms>", ...) for an arm it lacks.
[[nodiscard]] SweepArms split_into_arms(const SweepResults& sweep, const ReportArms& arms);

}  // namespace vssga::app
