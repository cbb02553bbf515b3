#include "vssga/app/cli/command_tune.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/cli/stop_signals.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/tune/algorithm_choice.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/simulation_setup.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {
namespace {

struct TuneArguments {
  std::string config_file, out, resume;
  std::vector<int> cases;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> algorithm, plant;
  std::optional<std::int64_t> generations, population;
  std::size_t threads = 0;
  std::optional<int> lanes;
  double checkpoint_interval_s = std::chrono::duration<double>(kCheckpointInterval).count();
  bool no_vss = false, print_config = false, quiet = false, force = false;
  std::optional<int> stop_after;
};

/// runs/<date>-<time>, or with -2, -3, ... when another run took it (several started in the
/// same second), made here by mkdir so that parallel starts never share one.
std::filesystem::path new_default_run_directory() {
  const auto now = std::chrono::system_clock::now();
  return create_unique_directory(
      "runs",
      fmt::format("{:%Y%m%d-%H%M%S}", fmt::localtime(std::chrono::system_clock::to_time_t(now))),
      "--out");
}

/// `status`, after saying on stderr that the run stopped when it did and --quiet silenced the
/// runner's own line: a stop is always said.
int said_if_stopped(int status, const TuneArguments& args, const std::filesystem::path& dir) {
  if (status == 130 && args.quiet) {
    std::cerr << fmt::format("vssga tune: stopped; resume with: vssga tune --resume {}\n",
                             dir.string());
  }
  return status;
}

int run_tune(const TuneArguments& args) {
  TuneRunOptions options;
  options.threads = args.threads;
  if (args.lanes) {
    options.lanes = *args.lanes;
    (void)sim::lane_kernel_for(*args.lanes, "--lanes");  // refused before any write
  }
  options.quiet = args.quiet;
  options.stop_after_generation = args.stop_after;
  options.checkpoint_interval =
      std::chrono::milliseconds(std::llround(args.checkpoint_interval_s * 1000));
  if (args.quiet) spdlog::set_level(spdlog::level::warn);

  if (!args.resume.empty()) {
    const std::filesystem::path dir(args.resume);
    options.stop = install_stop_signal_handlers(
        fmt::format("continue with: vssga tune --resume {}", args.resume));
    const auto config_path = dir / layout::kConfig;
    if (!std::filesystem::exists(config_path)) {
      throw core::InputError(
          "--resume", "a run directory with config.toml",
          fmt::format("\"{}\" (no config.toml: a run stopped before writing it has nothing to "
                      "resume; run its original command again)",
                      args.resume));
    }
    const TuneConfig config = parse_tune_config(
        read_text_file(config_path.string(), "--resume", kMaxInputFileBytes), config_path.string());
    return said_if_stopped(run_tuning(config, dir, options), args, dir);
  }

  TuneConfig config;
  if (!args.config_file.empty()) {
    config = parse_tune_config(read_text_file(args.config_file, "--config", kMaxInputFileBytes),
                               args.config_file);
  }
  if (!args.cases.empty()) config.run.cases = args.cases;
  if (args.seed) config.run.seed = *args.seed;
  if (args.generations) config.ga.generations = *args.generations;
  if (args.population) config.ga.population = *args.population;
  if (args.no_vss) config.vss.enabled = false;
  if (args.algorithm) config.ga.algorithm = *args.algorithm;
  if (args.plant) config.simulation.servo.plant = parse_plant(*args.plant, "--plant");
  config.validate();
  if (is_baseline(config)) (void)require_baseline_starter();  // before the output directory
  if (args.print_config) {
    std::cout << to_toml(config);
    if (config.simulation.lanes !=
        0) {  // read, but a run option: not part of the configuration's text
      std::cout << fmt::format(
          "\n# simulation.lanes = {} was read: a run option like --threads, left out of the "
          "configuration above and of its hash\n",
          config.simulation.lanes);
    }
    return 0;
  }
  (void)run_lanes(config, args.lanes, "--lanes");  // before the output directory
  const std::string out = args.out.empty() ? new_default_run_directory().string() : args.out;
  const auto dir = prepare_output_directory(out, "--out", args.force);
  options.stop = install_stop_signal_handlers(
      fmt::format("continue with: vssga tune --resume {} (or, if it stopped before writing {}, "
                  "the same command again)",
                  dir.string(), (dir / layout::kConfig).string()));
  spdlog::info("vssga tune: cases {}, seed {}, population {}, generations {}, {}, output {}",
               fmt::join(config.run.cases, ","), config.run.seed, config.ga.population,
               config.ga.generations,
               is_baseline(config) ? "pagmo " + config.ga.algorithm
                                   : std::string(config.vss.enabled ? "VSS on" : "VSS off"),
               dir.string());
  const int status = said_if_stopped(run_tuning(config, dir, options), args, dir);
  if (status == 0 && !args.quiet) {
    std::cout << read_text_file((dir / layout::kSummaryMarkdown).string(), "summary",
                                kMaxRunFileBytes);
  }
  return status;
}

}  // namespace

void register_tune_command(CLI::App& app) {
  auto args = std::make_shared<TuneArguments>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "Tune the 12 gains with the VSS-GA (default: the method's experiment, cases 1-4)");
  std::vector<CLI::Option*> settings;
  settings.push_back(
      cmd->add_option("--config", args->config_file, "TOML configuration (see --print-config)"));
  settings.push_back(cmd->add_flag("--print-config", args->print_config,
                                   "print the effective configuration as TOML"));
  // Ranges checked by CLI11 before anything runs: a negative value must not wrap around into
  // an unsigned one (--seed -1), and the flag is named rather than the config field.
  settings.push_back(cmd->add_option("--case", args->cases, "case 1-4 (repeatable)")
                         ->transform(in_range(kCaseRange)));
  settings.push_back(
      cmd->add_option("--seed", args->seed, "master seed")->transform(in_range(kSeedRange)));
  settings.push_back(
      cmd->add_option("--generations", args->generations, "generations after the initial one")
          ->transform(in_range(kGenerationsRange)));
  settings.push_back(cmd->add_option("--population", args->population, "individuals per generation")
                         ->transform(in_range(kPopulationRange)));
  cmd->add_option("--threads", args->threads,
                  "worker threads (0: all cores); results do not depend on it")
      ->transform(in_range(kThreadsRange));
  cmd->add_option("--lanes", args->lanes,
                  "gain sets per SIMD batch (0: widest this CPU runs, 1: scalar; default: "
                  "simulation.lanes of the configuration, 0); results do not depend on it")
      ->transform(in_range(kLanesRange));
  settings.push_back(
      cmd->add_flag("--no-vss", args->no_vss, "the same GA without the variable search space"));
  // Checked by TuneConfig::validate, which names the valid algorithms (ga.algorithm).
  settings.push_back(cmd->add_option("--plant", args->plant,
                                     "servo loop: ideal (exact sensing) or puma (encoders, "
                                     "delay, torque limits; docs/METHOD.md 4.1)"));
  settings.push_back(cmd->add_option("--algorithm", args->algorithm,
                                     "vss-ga (default) or a pagmo baseline: sga, de, sade, "
                                     "de1220, pso, pso_gen, cmaes, xnes, gaco, sea"));
  settings.push_back(cmd->add_option(
      "--out", args->out,
      "output directory (default runs/<date>-<time>, or with -2, -3, ... when taken)"));
  settings.push_back(
      cmd->add_flag("--force", args->force, "write into an existing output directory"));
  auto* resume =
      cmd->add_option("--resume", args->resume,
                      "continue the run in this directory (its config.toml decides everything)");
  for (CLI::Option* option : settings) resume->excludes(option);
  cmd->add_flag("--quiet", args->quiet, "no progress lines");
  cmd->add_option("--checkpoint-interval", args->checkpoint_interval_s,
                  "the shortest time between two checkpoints of a running case, in seconds "
                  "(default 2; 0: after every generation); also on --resume")
      ->transform(number_in(0, kMaxCheckpointIntervalS, "seconds"));
  cmd->add_option("--stop-after-generation", args->stop_after,
                  "testing: stop as on Ctrl-C after this generation")
      ->group("");
  cmd->callback([args] {
    const int status = run_tune(*args);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace vssga::app
