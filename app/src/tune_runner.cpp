#include "tune_runner.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <memory>

#include "checkpoint.hpp"
#include "gain_tuning_problem.hpp"
#include "tracking_report.hpp"
#include "tune_outputs.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/ga/genetic_algorithm.hpp"
#include "vssga/sim/puma560.hpp"

namespace vssga::app {
namespace {

void on_signal(int) { stop_requested().store(true); }

std::string eta(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 60 ? fmt::format("{}m{:02d}s", s / 60, s % 60) : fmt::format("{}s", s);
}

}  // namespace

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

void install_stop_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

int run_tuning(const TuneConfig& config, const std::filesystem::path& run_dir,
               const TuneRunOptions& options) {
  const std::string hash = config_hash(config);
  std::filesystem::create_directories(run_dir);
  core::write_file_atomically(run_dir / "config.toml", to_toml(config));
  const std::size_t threads = options.threads == 0 ? core::default_thread_count() : options.threads;
  const sim::SimulationConfig sim_config = make_simulation_config(config);
  const sim::RobotModel controller_model =
      sim::puma560().with_model_error(config.mass_scale, config.inertia_scale, config.payload_kg);

  for (const int case_number : config.cases) {
    const std::filesystem::path case_dir = run_dir / fmt::format("case{}", case_number);
    std::filesystem::create_directories(case_dir);
    if (std::filesystem::exists(case_dir / "best.json")) {
      if (!options.quiet) spdlog::info("case {}: already finished, skipped", case_number);
      continue;
    }
    auto simulator = std::make_shared<const sim::Simulator>(
        sim::puma560(), controller_model, make_trajectory_config(config, case_number), sim_config);
    const GainTuningProblem problem(simulator);
    core::BatchEvaluator evaluator(problem, threads);
    const ga::GeneticAlgorithm algorithm(make_ga_config(config), problem, evaluator);
    const auto checkpoint = case_dir / "checkpoint.vck";

    ga::GaState state;
    if (std::filesystem::exists(checkpoint)) {
      state = read_checkpoint(checkpoint, hash);
      if (!options.quiet) {
        spdlog::info("case {}: resuming after generation {}", case_number, state.next_generation - 1);
      }
    } else {
      state = algorithm.initialize();
      write_checkpoint(checkpoint, state, hash);
    }
    double elapsed_s = 0;
    const auto report = [&](const ga::GenerationRecord& r) {
      elapsed_s += r.wall_time_s;
      if (options.quiet) return;
      const double rate = r.wall_time_s > 0 ? static_cast<double>(r.evaluations) / r.wall_time_s : 0;
      const int remaining = config.generations - r.generation;
      const double per_generation = elapsed_s / std::max(1, r.generation - state.history.front().generation + 1);
      spdlog::info("case {} | gen {:>4}/{} | best Ev {:.6f} | {:<8} | {:7.1f} eval/s | ETA {}",
                   case_number, r.generation, config.generations, r.best_cost,
                   ga::to_string(r.vss_state), rate, eta(remaining * per_generation));
    };
    while (!algorithm.finished(state)) {
      algorithm.step(state, report);
      write_checkpoint(checkpoint, state, hash);
      const bool hook = options.stop_after_generation &&
                        state.next_generation - 1 >= *options.stop_after_generation;
      if (stop_requested().load() || hook) {
        write_history_files(case_dir, state);
        if (!options.quiet) spdlog::warn("stopped after generation {} of case {}; resume with: vssga tune --resume {}",
                     state.next_generation - 1, case_number, run_dir.string());
        return 130;
      }
    }
    write_history_files(case_dir, state);
    write_tune_plots(case_dir, state, case_number);
    // Tracking of the best gains, for the plots (and the CSV behind them).
    TraceRecorder recorder;
    sim::SimulationWorkspace ws;
    (void)simulator->run(gains_from_point(state.best.x), ws, &recorder);
    write_tracking_report(case_dir, "best_", recorder.samples(),
                          simulator->trajectory().config().plane,
                          fmt::format("case {} best gains", case_number));
    // best.json last: its presence marks the case finished.
    write_best_json(case_dir, state, config, case_number, hash);
    std::filesystem::remove(checkpoint);
    if (!options.quiet) {
      spdlog::info("case {}: best Ev {:.6f} after {} evaluations ({} cache hits)", case_number,
                   state.best.result.cost, state.evaluations, state.cache_hits);
    }
  }
  write_summary(run_dir, config);
  return 0;
}

}  // namespace vssga::app
