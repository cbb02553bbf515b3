#include "vssga/app/cli/command_simulate.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "vssga/app/cli/cli_values.hpp"
#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/cli/stop_signals.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/plot/tracking_report.hpp"
#include "vssga/app/tune/single_simulation.hpp"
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
  std::string plant = "ideal";
  double trace_period_s = 0;  ///< 0: the error sample period
  bool no_friction = false, enforce_limits = false, json = false;
  std::string out;
};

void run_simulate(const SimulateArguments& args) {
  const sim::Gains gains = parse_gains(args.kp, args.kv);
  SingleSimulationSettings settings;
  settings.case_number = args.case_number;
  settings.integrator = args.integrator;
  settings.friction = args.no_friction ? "none" : args.friction;
  settings.error = args.error_measure;
  settings.servo_period_s = args.servo_period_s;
  settings.substeps = args.substeps;
  settings.enforce_joint_limits = args.enforce_limits;
  settings.plant = args.plant;
  settings.robot_file = args.robot;
  // Settings errors name the flag the user typed, not the configuration field behind it.
  const auto simulator =
      make_single_simulator(settings, {"--case", "--integrator", "--friction", "--error",
                                       "--servo-period", "--substeps", "--plant"});
  // A trace period is a whole number of servo periods (the loop records at servo instants).
  std::size_t trace_steps = 0;
  if (args.trace_period_s != 0) {
    const double ratio = args.trace_period_s / simulator->config().servo_period_s;
    if (!(ratio >= 1) || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      throw core::InputError(
          "--trace-period",
          fmt::format("a whole multiple of the servo period {} s (that period: every servo step)",
                      core::format_number(simulator->config().servo_period_s)),
          core::format_number(args.trace_period_s));
    }
    if (args.out.empty()) {
      throw core::InputError("--trace-period", "--out DIR as well (it sets trajectory.csv's rows)",
                             "no --out");
    }
    trace_steps = static_cast<std::size_t>(std::lround(ratio));
  }
  // Created only once everything is known to be valid: a refused run leaves nothing behind.
  std::filesystem::path out_dir;
  if (!args.out.empty()) out_dir = prepare_output_directory(args.out, "--out", true);
  sim::SimulationWorkspace ws;
  TraceRecorder recorder(trace_steps);
  // One simulation cannot be cut short (up to a minute at 10^7 steps): a signal is honoured
  // after it, before anything is written.
  const StopToken stop = install_stop_signal_handlers("nothing more is written");
  const sim::SimulationOutcome outcome =
      simulator->run(gains, ws, args.out.empty() ? nullptr : &recorder);
  exit_if_stopped(stop, "simulate", "after the simulation, before writing anything");

  bool plotted = false;
  if (!args.out.empty()) {
    plotted = write_tracking_report(
        out_dir, "", recorder.samples(), simulator->trajectory().config().plane,
        fmt::format("case {}", args.case_number), {}, tracking_servo(simulator->config()));
  }
  if (args.json) {
    nlohmann::json j;
    for_each_outcome_field(outcome, [&j](const char* key, const auto& value) { j[key] = value; });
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
                           outcome.steps, outcome.max_joint_limit_excursion_rad)
            << fmt::format("  peak |tau| [N m]: {:.4g}\n", fmt::join(outcome.peak_torque_nm, ", "))
            << fmt::format("  peak |tau| / limit: {:.3f}{}\n",
                           fmt::join(outcome.peak_torque_ratio, ", "),
                           simulator->config().servo.has_torque_limits()
                               ? ""
                               : " (against the PUMA 560's maximum torques: no limits set)")
            << fmt::format("  saturated fraction of servo steps: {:.4f}\n",
                           fmt::join(outcome.saturated_fraction, ", "));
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
  cmd->add_option("--plant", args->plant,
                  "servo loop: ideal (exact sensing) or puma (encoders, delay, torque limits)")
      ->capture_default_str();
  cmd->add_option("--trace-period", args->trace_period_s,
                  "with --out: one trajectory.csv row every this many seconds, a multiple of the "
                  "servo period (default: the error samples)");
  cmd->add_option("--out", args->out, "write trajectory.csv and plots (PNG, SVG) here");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace vssga::app
