#include "tune_runner.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <memory>
#include <nlohmann/json.hpp>

#include "checkpoint.hpp"
#include "gain_tuning_problem.hpp"
#include "output_directory.hpp"
#include "robot_source.hpp"
#include "tracking_report.hpp"
#include "tune_outputs.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/error.hpp"
#include "vssga/ga/genetic_algorithm.hpp"
#include "vssga/sim/puma560.hpp"

namespace vssga::app {
namespace {

void on_signal(int) {
  // The first signal asks for a clean stop after the current generation. A second one means
  // "now": every file on disk is complete (atomic writes), the last checkpoint included, so
  // exiting at once loses at most the generation in progress. Only async-signal-safe calls.
  if (stop_requested().exchange(true)) {
    static const char kMessage[] =
        "vssga: second interrupt: exiting now; the last checkpoint is intact (resume with "
        "vssga tune --resume DIR)\n";
    (void)!::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(130);
  }
}

/// A finished case's best.json must come from this configuration; anything else in the
/// directory (an edited config.toml, a copied case) would be silently mixed in otherwise.
void check_finished_case(const std::filesystem::path& best_path, const std::string& hash) {
  const std::string name = best_path.string();
  nlohmann::json best;
  try {
    best = nlohmann::json::parse(read_text_file(name, "--resume"));
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(name, "the best.json of a finished case", e.what());
  }
  const std::string found = best.is_object() && best.value("config_hash", nlohmann::json()).is_string()
                                ? best["config_hash"].get<std::string>()
                                : std::string("none");
  if (found != hash) {
    throw core::InputError(name, fmt::format("a case of this configuration (hash {})", hash),
                           fmt::format("hash {}", found));
  }
}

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
  // One process per run directory; under the lock, any temporary file is a leftover of a
  // killed run (never read: only complete files are renamed into place) and is removed.
  const DirectoryLock lock(run_dir, "run directory");
  core::remove_temporary_files(run_dir);
  core::write_file_atomically(run_dir / "config.toml", to_toml(config));
  const std::size_t threads = options.threads == 0 ? core::default_thread_count() : options.threads;
  const sim::SimulationConfig sim_config = make_simulation_config(config);
  const sim::RobotModel controller_model =
      sim::puma560().with_model_error(config.mass_scale, config.inertia_scale, config.payload_kg);

  for (const int case_number : config.cases) {
    const std::filesystem::path case_dir = run_dir / fmt::format("case{}", case_number);
    std::filesystem::create_directories(case_dir);
    core::remove_temporary_files(case_dir);
    if (std::filesystem::exists(case_dir / "best.json")) {
      check_finished_case(case_dir / "best.json", hash);
      // Killed between best.json and the removal of the checkpoint: finish that step.
      std::filesystem::remove(case_dir / "checkpoint.vck");
      if (!options.quiet) spdlog::info("case {}: already finished, skipped", case_number);
      continue;
    }
    auto simulator = std::make_shared<const sim::Simulator>(
        sim::puma560(), controller_model, make_trajectory_config(config, case_number), sim_config);
    const GainTuningProblem simulation_problem(simulator);
    // An evaluation that throws or returns a non-finite Ev gets the penalty (and counts as
    // diverged) instead of ending the run; the first one is logged with its gains.
    const core::ContainedProblem problem(
        simulation_problem, sim_config.penalty, [case_number](const core::EvaluationFailure& f) {
          spdlog::error("case {}: an evaluation failed and was given the penalty (further "
                        "failures are counted, not logged): Kv = [{}], Kp = [{}]: {}",
                        case_number, fmt::join(f.x.begin(), f.x.begin() + 6, ", "),
                        fmt::join(f.x.begin() + 6, f.x.end(), ", "), f.cause);
        });
    core::BatchEvaluator evaluator(problem, threads);
    const ga::GeneticAlgorithm algorithm(make_ga_config(config), problem, evaluator);
    const auto checkpoint = case_dir / "checkpoint.vck";

    ga::GaState state;
    if (std::filesystem::exists(checkpoint)) {
      state = read_checkpoint(checkpoint, hash);
      try {
        algorithm.check_compatible(state);
      } catch (const std::invalid_argument& e) {
        throw core::InputError(fmt::format("checkpoint {}", checkpoint.string()),
                               "a GA state of this configuration", e.what());
      }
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
    while (true) {
      const bool hook = options.stop_after_generation &&
                        state.next_generation - 1 >= *options.stop_after_generation;
      if (stop_requested().load() || hook) {
        write_history_files(case_dir, state);
        if (problem.failures() > 0) {
          spdlog::warn("case {}: {} evaluations failed in this session and were given the penalty",
                       case_number, problem.failures());
        }
        if (!options.quiet) spdlog::warn("stopped after generation {} of case {}; resume with: vssga tune --resume {}",
                     state.next_generation - 1, case_number, run_dir.string());
        return 130;
      }
      if (algorithm.finished(state)) break;
      algorithm.step(state, report);
      write_checkpoint(checkpoint, state, hash);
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
    if (problem.failures() > 0) {
      spdlog::warn("case {}: {} evaluations failed (exception or non-finite Ev) and were given "
                   "the penalty {}", case_number, problem.failures(), sim_config.penalty);
    }
    if (!options.quiet) {
      spdlog::info("case {}: best Ev {:.6f} after {} evaluations ({} cache hits)", case_number,
                   state.best.result.cost, state.evaluations, state.cache_hits);
    }
  }
  write_summary(run_dir, config);
  return 0;
}

}  // namespace vssga::app
