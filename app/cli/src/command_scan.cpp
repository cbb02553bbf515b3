#include "vssga/app/cli/command_scan.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>
#include <optional>

#include "vssga/app/cli/cli_values.hpp"
#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/cli/stop_signals.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/tune/case_simulator.hpp"
#include "vssga/app/tune/landscape_scan.hpp"
#include "vssga/app/tune/simulation_setup.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

struct ScanArguments {
  int case_number = 0;
  std::string config_file;
  std::optional<std::string> plant;
  std::string kp = "10000", kv = "200";
  std::string x = "kp_scale:0.1:30:25", y = "kv_scale:0.25:5:17";
  std::size_t threads = 0;
  std::optional<int> lanes;
  std::string out;
};

int run_scan(const ScanArguments& args) {
  const sim::Gains base = parse_gains(args.kp, args.kv);
  const ScanAxis x = ScanAxis::parse(args.x, "--x");
  const ScanAxis y = ScanAxis::parse(args.y, "--y");
  // The case as a tuning run of the configuration has it (simulation, trajectory, model error).
  TuneConfig config;
  if (!args.config_file.empty()) {
    config = parse_tune_config(read_text_file(args.config_file, "--config", kMaxInputFileBytes),
                               args.config_file);
  }
  if (args.plant) config.simulation.servo.plant = parse_plant(*args.plant, "--plant");
  config.run.cases = {args.case_number};
  config.validate();
  const int lanes = run_lanes(config, args.lanes, "--lanes");
  auto simulator = make_case_simulator(config, tuning_robot(config), args.case_number);
  // Created only once everything is known to be valid: a refused scan leaves nothing behind.
  const std::filesystem::path dir = prepare_output_directory(args.out, "--out", true);
  const StopToken stop = install_stop_signal_handlers("the scan writes nothing more");
  const Landscape landscape = scan_landscape(simulator, base, x, y, args.threads, lanes, stop);
  if (stop.stop_requested()) {
    std::cerr << "vssga: scan stopped by a signal; nothing written\n";
    return 130;
  }
  write_landscape(dir, landscape,
                  fmt::format("case {}, plant {}: Ev over {} x {}", args.case_number,
                              to_word(config.simulation.servo.plant), x.name(), y.name()),
                  PlotOptions{stop, {}});
  const ScanPoint& best = landscape.optimum();
  std::cout << fmt::format(
                   "case {}: {} grid points, optimum Ev = {:.9g} at {} = {:.6g}, {} = {:.6g}\n",
                   args.case_number, landscape.points.size(), best.ev, x.name(),
                   x.values()[best.ix], y.name(), y.values()[best.iy])
            << fmt::format("  gains: kp = [{}], kv = [{}]\n", fmt::join(best.gains.kp, ", "),
                           fmt::join(best.gains.kv, ", "))
            << fmt::format("  on the grid's edge: {}\n",
                           best.ix == 0 || best.iy == 0 || best.ix + 1 == x.values().size() ||
                                   best.iy + 1 == y.values().size()
                               ? "yes (the optimum may lie outside it)"
                               : "no")
            << "  wrote " << (dir / "scan.csv").string() << " and the heat map scan.{png,svg}\n";
  return 0;
}

}  // namespace

void register_scan_command(CLI::App& app) {
  auto args = std::make_shared<ScanArguments>();
  CLI::App* cmd = app.add_subcommand(
      "scan",
      "Ev over a grid of gains (a common Kp scale against a common Kv scale, or any two "
      "gains) around a base gain set: scan.csv and a heat map");
  cmd->add_option("--case", args->case_number, "trajectory case 1-4")
      ->required()
      ->transform(in_range(kCaseRange));
  cmd->add_option("--config", args->config_file,
                  "tune configuration (TOML) whose simulation, trajectory and model_error "
                  "settings the case takes");
  cmd->add_option("--plant", args->plant, "servo loop: ideal or puma (wins over --config's)");
  cmd->add_option("--kp", args->kp, "base Kp: one value for all six axes or six comma-separated")
      ->capture_default_str();
  cmd->add_option("--kv", args->kv, "base Kv: one value for all six axes or six comma-separated")
      ->capture_default_str();
  cmd->add_option("--x", args->x,
                  "x axis NAME:LOW:HIGH:POINTS[:log|:lin], NAME kp_scale, kv_scale (of the base "
                  "gains), kp1..kp6 or kv1..kv6 (values)")
      ->capture_default_str();
  cmd->add_option("--y", args->y, "y axis, as --x")->capture_default_str();
  cmd->add_option("--threads", args->threads, "evaluator threads (default: all cores)")
      ->transform(in_range(kThreadsRange));
  cmd->add_option("--lanes", args->lanes, "gain sets per SIMD batch: 0 automatic, 1, 2, 4, 8")
      ->transform(in_range(kLanesRange));
  cmd->add_option("--out", args->out, "output directory (scan.csv, scan.png, scan.svg)")
      ->required();
  cmd->callback([args] {
    const int status = run_scan(*args);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace vssga::app
