#include "vssga/app/cli/command_simulate.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "vssga/app/cli/cli_values.hpp"
#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/cli/stop_signals.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/plot/tracking_report.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/simulation_setup.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

struct SimulateArguments {
  int case_number = 0;
  std::string kp = "10000", kv = "200";
  double servo_period_s = 1e-3;
  int substeps = 1;
  std::string integrator = "rk4", friction = "full", error_measure = "position", robot;
  bool no_friction = false, enforce_limits = false, json = false;
  std::string out;
};

void run_simulate(const SimulateArguments& args) {
  sim::Gains gains;
  gains.kp = parse_per_axis(args.kp, "--kp");
  gains.kv = parse_per_axis(args.kv, "--kv");
  for (int i = 0; i < 6; ++i) {
    if (!(gains.kp[i] > 0))
      throw core::InputError("--kp", "gains > 0", core::format_number(gains.kp[i]));
    if (!(gains.kv[i] > 0))
      throw core::InputError("--kv", "gains > 0", core::format_number(gains.kv[i]));
  }
  sim::SimulationConfig config;
  config.servo_period_s = args.servo_period_s;
  config.substeps = args.substeps;
  config.integrator = parse_integrator(args.integrator, "--integrator");
  config.plant_friction =
      args.no_friction ? sim::FrictionMode::None : parse_friction(args.friction, "--friction");
  config.error_measure = parse_error_measure(args.error_measure, "--error");
  config.enforce_joint_limits = args.enforce_limits;
  if (args.case_number < 1 || args.case_number > 4) {
    throw core::InputError("--case", "a case number 1, 2, 3 or 4",
                           std::to_string(args.case_number));
  }
  const sim::TrajectoryConfig trajectory = sim::case_trajectory(args.case_number);
  const sim::RobotModel plant = load_robot(args.robot);

  // Settings errors name the flag the user typed, not the configuration field behind it.
  try {
    config.validate(trajectory);
  } catch (const core::InputError& e) {
    const std::string field = e.field();
    const std::string flag = field == "simulation.servo_period_s" ? "--servo-period"
                             : field == "simulation.substeps"     ? "--substeps"
                                                                  : field;
    std::string message = e.what();
    if (message.starts_with(field)) message.replace(0, field.size(), flag);
    throw core::InputError(message);
  }
  const sim::Simulator simulator(plant, plant, trajectory, config);
  // Created only once everything is known to be valid: a refused run leaves nothing behind.
  std::filesystem::path out_dir;
  if (!args.out.empty()) out_dir = prepare_output_directory(args.out, "--out", true);
  sim::SimulationWorkspace ws;
  TraceRecorder recorder;
  // One simulation cannot be cut short (up to a minute at 10^7 steps): a signal is honoured
  // after it, before anything is written.
  const StopToken stop = install_stop_signal_handlers("nothing more is written");
  const sim::SimulationOutcome outcome =
      simulator.run(gains, ws, args.out.empty() ? nullptr : &recorder);
  exit_if_stopped(stop, "simulate", "after the simulation, before writing anything");

  bool plotted = false;
  if (!args.out.empty()) {
    plotted = write_tracking_report(out_dir, "", recorder.samples(), trajectory.plane,
                                    fmt::format("case {}", args.case_number));
  }
  if (args.json) {
    nlohmann::json j;
    j["Ev"] = outcome.ev;
    j["max_error_m"] = outcome.max_error_m;
    j["rms_error_m"] = outcome.rms_error_m;
    j["diverged"] = outcome.diverged;
    j["steps"] = outcome.steps;
    j["divergence_reason"] = sim::to_string(outcome.reason);
    j["stop_time_s"] = outcome.stop_time_s;
    j["max_joint_limit_excursion_rad"] = outcome.max_joint_limit_excursion_rad;
    std::cout << j.dump() << '\n';
    return;
  }
  std::cout << fmt::format("case {}: Ev = {:.9g}\n", args.case_number, outcome.ev)
            << fmt::format("  max position error = {:.6g} m, RMS = {:.6g} m\n", outcome.max_error_m,
                           outcome.rms_error_m)
            << fmt::format("  diverged: {}{}\n", outcome.diverged ? "yes" : "no",
                           outcome.diverged
                               ? fmt::format(" ({} at t = {:.3f} s)",
                                             sim::to_string(outcome.reason), outcome.stop_time_s)
                               : "")
            << fmt::format("  servo steps: {}, largest joint-limit excursion: {:.4f} rad\n",
                           outcome.steps, outcome.max_joint_limit_excursion_rad);
  if (!args.out.empty())
    std::cout << "  wrote " << out_dir.string() << "/trajectory.csv"
              << (plotted ? " and plots\n" : " (plots not rendered: see the warnings)\n");
}

}  // namespace

void register_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArguments>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one case with given gains; print Ev");
  cmd->add_option("--case", args->case_number, "trajectory case 1-4")
      ->required()
      ->transform(in_range(kCaseRange));
  cmd->add_option("--kp", args->kp, "Kp: one value for all six axes or six comma-separated")
      ->capture_default_str();
  cmd->add_option("--kv", args->kv, "Kv: one value for all six axes or six comma-separated")
      ->capture_default_str();
  cmd->add_option("--servo-period", args->servo_period_s, "servo period [s]")
      ->capture_default_str();
  cmd->add_option("--substeps", args->substeps, "integrator steps per servo period")
      ->capture_default_str();
  cmd->add_option("--integrator", args->integrator, "rk4 or euler (semi-implicit)")
      ->capture_default_str();
  auto* friction =
      cmd->add_option("--friction", args->friction, "plant friction: full, viscous or none")
          ->capture_default_str();
  cmd->add_flag("--no-friction", args->no_friction, "short for --friction none")
      ->excludes(friction);
  cmd->add_option("--error", args->error_measure, "error in Ev: position or pose")
      ->capture_default_str();
  cmd->add_flag("--enforce-limits", args->enforce_limits, "stop as diverged beyond a joint limit");
  cmd->add_option("--robot", args->robot, "robot file (JSON) for plant and controller model");
  cmd->add_option("--out", args->out, "write trajectory.csv and plots (PNG, SVG) here");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace vssga::app
