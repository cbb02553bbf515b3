#pragma once
/// The simulator of one case of a tuning configuration: the one place that puts a case
/// together (plant, controller model, trajectory, simulation settings), for the validation of
/// a configuration, `vssga tune` and Python's tune.

#include <memory>
#include <string>

#include "vssga/app/tune/tune_config.hpp"
#include "vssga/sim/robot_model.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// The arm that a configuration's cases are tuned on: the built-in PUMA 560, since a tuning
/// configuration names no robot file (`vssga simulate --robot` and `vssga dynamics --robot` are
/// the commands that take one; robot_source.hpp).
[[nodiscard]] sim::RobotModel tuning_robot(const TuneConfig& config);

/// The controller's own model of `robot`: the configuration's [model_error] applied to it.
/// Throws core::InputError naming the model_error field that the perturbed model refuses.
[[nodiscard]] sim::RobotModel controller_model(const TuneConfig& config,
                                               const sim::RobotModel& robot);

/// `robot` carrying simulation.plant_payload_kg at its tool (robot itself without one): the
/// plant of a configuration's cases.
[[nodiscard]] sim::RobotModel loaded_plant(const TuneConfig& config, const sim::RobotModel& robot);

/// Case `case_number` of `config`: loaded_plant(config, robot) as the plant, so the controller
/// does not know the plant's payload, controller_model(config, robot) in
/// the controller, make_trajectory_config(config, case_number) and
/// make_simulation_config(config). Throws core::InputError as sim::Simulator does (a path the
/// arm cannot follow, a settings field) and as controller_model.
[[nodiscard]] std::shared_ptr<const sim::Simulator> make_case_simulator(
    const TuneConfig& config, const sim::RobotModel& robot, int case_number);

/// What the function case `case_number` of `config` evaluates depends on: the configuration
/// without what only the optimiser reads ([ga], [gains], [vss], run.seed) and with that one
/// case, as TOML. Two cases with the same key give every gain set the same Ev, bit for bit
/// (the robot is the built-in one, the lane width changes no bit), so their runs may evaluate
/// their points in one batch (core::EvaluationRendezvous, `vssga sweep --lockstep`).
[[nodiscard]] std::string evaluation_key(const TuneConfig& config, int case_number);

}  // namespace vssga::app
