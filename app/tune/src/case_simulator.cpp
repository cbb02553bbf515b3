#include "vssga/app/tune/case_simulator.hpp"

#include "vssga/sim/puma560.hpp"

namespace vssga::app {

sim::RobotModel tuning_robot(const TuneConfig& /*config*/) {
  return sim::puma560();
}

sim::RobotModel controller_model(const TuneConfig& config, const sim::RobotModel& robot) {
  return robot.with_model_error(config.model_error.mass_scale, config.model_error.inertia_scale,
                                config.model_error.payload_kg);
}

sim::RobotModel loaded_plant(const TuneConfig& config, const sim::RobotModel& robot) {
  const double payload = config.simulation.plant_payload_kg.value_or(0.0);
  // The same point mass as the model's payload, on the plant's side; none: the robot itself.
  return payload == 0.0 ? robot : robot.with_model_error(1.0, 1.0, payload);
}

std::shared_ptr<const sim::Simulator> make_case_simulator(const TuneConfig& config,
                                                          const sim::RobotModel& robot,
                                                          int case_number) {
  return std::make_shared<const sim::Simulator>(
      loaded_plant(config, robot), controller_model(config, robot),
      make_trajectory_config(config, case_number), make_simulation_config(config));
}

std::string evaluation_key(const TuneConfig& config, int case_number) {
  TuneConfig function = config;
  function.ga = GaSettings{};
  function.gains = GainSettings{};
  function.vss = VssSettings{};
  function.run.seed = 0;
  function.run.cases = {case_number};
  return to_toml(function);
}

}  // namespace vssga::app
