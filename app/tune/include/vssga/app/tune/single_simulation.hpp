#pragma once
/// One simulation outside a tuning run, as `vssga simulate` and Python's simulate and evaluate
/// set it up: a case's trajectory with the simulator's own defaults, one robot as plant and
/// controller model, and settings given as words and numbers by the caller, whose errors name
/// the caller's argument (a flag, a Python keyword) rather than a configuration field.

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

}  // namespace vssga::app
