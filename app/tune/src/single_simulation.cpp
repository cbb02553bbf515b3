#include "vssga/app/tune/single_simulation.hpp"

#include <string>

#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/simulation_setup.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {

std::shared_ptr<const sim::Simulator> make_single_simulator(
    const SingleSimulationSettings& settings, const SingleSimulationNames& names) {
  sim::SimulationConfig config;
  config.servo_period_s = settings.servo_period_s;
  config.substeps = settings.substeps;
  config.integrator = parse_integrator(settings.integrator, names.integrator);
  config.plant_friction = parse_friction(settings.friction, names.friction);
  config.error_measure = parse_error_measure(settings.error, names.error);
  config.servo = sim::servo_loop_of(parse_plant(settings.plant, names.plant));
  config.enforce_joint_limits = settings.enforce_joint_limits;
  if (settings.case_number < 1 || settings.case_number > 4) {
    throw core::InputError(names.case_number, "a case number 1, 2, 3 or 4",
                           std::to_string(settings.case_number));
  }
  const sim::TrajectoryConfig trajectory = sim::case_trajectory(settings.case_number);
  const sim::RobotModel robot = load_robot(settings.robot_file);
  // SimulationConfig::validate names the configuration's fields; the caller typed another name.
  try {
    config.validate(trajectory);
  } catch (const core::InputError& e) {
    const std::string field = e.field();
    const std::string name = field == "simulation.servo_period_s" ? names.servo_period_s
                             : field == "simulation.substeps"     ? names.substeps
                                                                  : field;
    std::string message = e.what();
    if (message.starts_with(field)) message.replace(0, field.size(), name);
    throw core::InputError(message);
  }
  return std::make_shared<const sim::Simulator>(robot, robot, trajectory, config);
}

}  // namespace vssga::app
