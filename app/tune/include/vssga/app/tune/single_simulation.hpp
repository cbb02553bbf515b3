#pragma once
/// One simulation outside a tuning run, as `vssga simulate` and Python's simulate and evaluate
/// set it up and report it: a case's trajectory with the simulator's own defaults, one robot as
/// plant and controller model, and settings given as words and numbers by the caller, whose errors
/// name the caller's argument (a flag, a Python keyword) rather than a configuration field.

#include <memory>
#include <string>

#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// The settings of one simulation, as a command takes them.
struct SingleSimulationSettings {
  int case_number = 0;
  std::string integrator = "rk4", friction = "full", error = "position";
  /// The servo loop by name: "ideal" or "puma" (docs/METHOD.md section 4.1).
  std::string plant = "ideal";
  double servo_period_s = 1e-3;
  int substeps = 1;
  bool enforce_joint_limits = false;
  /// A robot file (JSON) for plant and controller model; empty: the built-in PUMA 560.
  std::string robot_file;
};

/// What the caller calls each setting, for its errors ("--servo-period", "servo_period_s").
/// The robot file is named as load_robot names it ("--robot").
struct SingleSimulationNames {
  std::string case_number, integrator, friction, error, servo_period_s, substeps, plant;
};

/// The simulator of `settings`. Checks, in this order, the integrator, friction, error and plant
/// words, the case number (1-4), the robot file, then the settings against the trajectory;
/// throws core::InputError naming the setting by `names`.
[[nodiscard]] std::shared_ptr<const sim::Simulator> make_single_simulator(
    const SingleSimulationSettings& settings, const SingleSimulationNames& names);

/// The outcome of one simulation as keys and values, the one mapping behind `vssga simulate
/// --json` and Python's simulate(): calls f(key, value) for each key, in this order, the
/// value a double, bool, std::size_t or const char*. README.md lists the keys.
template <typename F>
void for_each_outcome_field(const sim::SimulationOutcome& outcome, F&& f) {
  f("Ev", outcome.ev);
  f("max_error_m", outcome.max_error_m);
  f("rms_error_m", outcome.rms_error_m);
  f("diverged", outcome.diverged);
  f("divergence_reason", sim::to_string(outcome.reason));
  f("steps", outcome.steps);
  f("stop_time_s", outcome.stop_time_s);
  f("max_joint_limit_excursion_rad", outcome.max_joint_limit_excursion_rad);
  f("peak_torque_nm", outcome.peak_torque_nm);
  f("peak_torque_ratio", outcome.peak_torque_ratio);
  f("saturated_fraction", outcome.saturated_fraction);
}

}  // namespace vssga::app
