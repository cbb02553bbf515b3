#include "vssga/app/tune/tune_runner.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "vssga/app/io/duration.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/plot/tracking_report.hpp"
#include "vssga/app/tune/algorithm_choice.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/app/tune/progress_display.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/tune_outputs.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/error.hpp"
#include "vssga/ga/genetic_algorithm.hpp"
#include "vssga/sim/puma560.hpp"

namespace vssga::app {
namespace {

/// A finished case's best.json must come from this configuration; anything else in the
/// directory (an edited config.toml, a copied case) would be silently mixed in otherwise.
void check_finished_case(const std::filesystem::path& best_path, const std::string& hash) {
  const std::string name = best_path.string();
  nlohmann::json best;
  try {
    best = nlohmann::json::parse(read_text_file(name, "--resume", kMaxInputFileBytes));
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(name, "the best.json of a finished case", e.what());
  }
  const std::string found =
      best.is_object() && best.value("config_hash", nlohmann::json()).is_string()
          ? best["config_hash"].get<std::string>()
          : std::string("none");
  if (found != hash) {
    throw core::InputError(name, fmt::format("a case of this configuration (hash {})", hash),
                           fmt::format("hash {}", found));
  }
}

/// A checkpoint of the VSS-GA holds no baseline state, one of a baseline does (the plugin then
/// checks that it is its algorithm's). The configuration hash tells them apart already; this
/// names the mix-up when a file was put together by hand.
void check_checkpoint_kind(const CheckpointContents& contents, const TuneConfig& config,
                           const std::string& file) {
  if (is_baseline(config) && contents.baseline_state.empty()) {
    throw core::InputError(
        file, fmt::format("the state of a {} run (a \"baseline\" field)", config.algorithm),
        "a VSS-GA checkpoint (no \"baseline\" field)");
  }
  if (!is_baseline(config) && !contents.baseline_state.empty()) {
    throw core::InputError(file, "a VSS-GA checkpoint",
                           "the state of a pagmo baseline (a \"baseline\" field)");
  }
}

}  // namespace

int run_lanes(const TuneConfig& config, std::optional<int> lanes, std::string_view option) {
  const int width = lanes.value_or(static_cast<int>(config.lanes));
  (void)sim::lane_kernel_for(width, lanes ? option : "simulation.lanes");
  return width;
}

int run_tuning(const TuneConfig& config, const std::filesystem::path& run_dir,
               const TuneRunOptions& options) {
  const std::string hash = config_hash(config);
  // Before anything is written: a lane width this CPU cannot run, and a build or installation
  // without the baselines, are refused.
  const int lanes = run_lanes(config, options.lanes, "lanes");
  const BaselineStarter baseline = is_baseline(config) ? require_baseline_starter() : nullptr;
  std::filesystem::create_directories(run_dir);
  // One process per run directory; under the lock, any temporary file is a leftover of a
  // killed run (never read: only complete files are renamed into place) and is removed.
  const DirectoryLock lock(run_dir, "run directory", layout::kLock, "run directory");
  core::remove_temporary_files(run_dir);
  // Everything is checked before anything is written: a run directory that holds another
  // configuration's results or checkpoints is refused as it is (--force, an edited
  // config.toml on --resume), so the stopped run stays resumable.
  for (const int case_number : config.cases) {
    const std::filesystem::path case_dir = layout::case_dir(run_dir, case_number);
    if (std::filesystem::exists(case_dir / layout::kBest)) {
      check_finished_case(case_dir / layout::kBest, hash);
    } else if (std::filesystem::exists(case_dir / layout::kCheckpoint)) {
      const auto path = case_dir / layout::kCheckpoint;
      check_checkpoint_kind(read_checkpoint_contents(path, {hash, case_number}), config,
                            fmt::format("checkpoint {}", path.string()));
    }
  }
  core::write_file_atomically(run_dir / layout::kConfig, to_toml(config));
  const std::size_t threads = options.threads == 0 ? core::default_thread_count() : options.threads;
  const sim::SimulationConfig sim_config = make_simulation_config(config);
  const sim::RobotModel controller_model =
      sim::puma560().with_model_error(config.mass_scale, config.inertia_scale, config.payload_kg);

  ProgressDisplay display(stderr, options.quiet);
  for (std::size_t case_index = 0; case_index < config.cases.size(); ++case_index) {
    const int case_number = config.cases[case_index];
    const std::size_t cases_after = config.cases.size() - case_index - 1;
    const std::filesystem::path case_dir = layout::case_dir(run_dir, case_number);
    std::filesystem::create_directories(case_dir);
    core::remove_temporary_files(case_dir);
    if (std::filesystem::exists(case_dir / layout::kBest)) {
      check_finished_case(case_dir / layout::kBest, hash);
      // Killed between best.json and the removal of the checkpoint: finish that step.
      std::filesystem::remove(case_dir / layout::kCheckpoint);
      display.message(fmt::format("case {}: already finished, skipped", case_number));
      continue;
    }
    auto simulator = std::make_shared<const sim::Simulator>(
        sim::puma560(), controller_model, make_trajectory_config(config, case_number), sim_config);
    const GainTuningProblem simulation_problem(simulator, lanes);
    // An evaluation that throws or returns a non-finite Ev gets the penalty (and counts as
    // diverged) instead of ending the run; the first one is logged with its gains.
    const core::ContainedProblem problem(simulation_problem, sim_config.penalty,
                                         log_first_failure(case_number));
    core::BatchEvaluator evaluator(problem, threads);
    // A stop gives up the VSS-GA's generation in hand (the step's strong guarantee keeps the
    // state before it); pagmo's state cannot be rolled back, so a baseline ends its generation.
    if (!baseline) evaluator.stop_when(options.stop.flag());
    const ga::GaConfig ga_config = make_ga_config(config);
    double elapsed_s = 0;
    int generations_timed = 0;
    // A baseline's progress counts evaluations: so far in the case, and in this session.
    std::size_t evaluations_done = 0, session_evaluations = 0;
    const auto report = [&](const ga::GenerationRecord& r) {
      elapsed_s += r.wall_time_s;
      ++generations_timed;
      ProgressSample sample;
      sample.case_number = case_number;
      sample.generation = r.generation;
      sample.generations = config.generations;
      sample.best_ev = r.best_cost;
      sample.vss_state = r.vss_state;
      sample.gains_outside = static_cast<int>(ga_config.space.count_outside(r.best_x));
      if (baseline) {
        evaluations_done += r.evaluations;
        session_evaluations += r.evaluations;
        sample.evaluations = evaluations_done;
        sample.evaluation_budget = evaluation_budget(config);
        estimate_from_evaluations(sample, session_evaluations, elapsed_s, cases_after);
        display.update(sample);
        return;
      }
      sample.evaluations_per_s =
          r.wall_time_s > 0 ? static_cast<double>(r.evaluations) / r.wall_time_s : 0;
      // Estimates from this session's generations (a resumed case has no earlier timings).
      const double per_generation = elapsed_s / generations_timed;
      sample.case_eta_s = std::max(0.0, (config.generations - r.generation) * per_generation);
      sample.job_eta_s = sample.case_eta_s + static_cast<double>(cases_after) *
                                                 (config.generations + 1) * per_generation;
      display.update(sample);
    };
    const auto checkpoint = case_dir / layout::kCheckpoint;
    const CheckpointOwner owner{hash, case_number};
    const ga::GeneticAlgorithm algorithm(ga_config, problem, evaluator);
    // The VSS-GA's state is `ga_state`; a baseline keeps its own in `baseline_case`.
    ga::GaState ga_state;
    std::unique_ptr<BaselineCase> baseline_case;
    const auto current_state = [&]() -> const ga::GaState& {
      return baseline_case ? baseline_case->state() : ga_state;
    };
    // What the checkpoint on disk holds: the state before generation `saved_generation`.
    int saved_generation = 0;
    std::size_t saved_evaluations = 0;
    std::chrono::steady_clock::time_point saved_at;
    const auto save = [&] {
      const ga::GaState& s = current_state();
      write_checkpoint(checkpoint, s, owner,
                       baseline_case ? baseline_case->saved_state() : std::string());
      saved_generation = s.next_generation;
      saved_evaluations = s.evaluations;
      saved_at = std::chrono::steady_clock::now();
    };
    if (std::filesystem::exists(checkpoint)) {
      CheckpointContents saved = read_checkpoint_contents(checkpoint, owner);
      const std::string file = fmt::format("checkpoint {}", checkpoint.string());
      check_checkpoint_kind(saved, config, file);
      if (baseline) {
        try {
          baseline_case = baseline(config, problem, evaluator, &saved, report);
        } catch (const std::invalid_argument& e) {
          throw core::InputError(
              file, fmt::format("a state of this {} run that can be continued", config.algorithm),
              e.what());
        }
      } else {
        ga_state = std::move(saved.state);
        try {
          algorithm.check_compatible(ga_state);
        } catch (const std::invalid_argument& e) {
          throw core::InputError(file, "a GA state of this configuration", e.what());
        }
      }
      saved_generation = current_state().next_generation;
      saved_evaluations = current_state().evaluations;
      saved_at = std::chrono::steady_clock::now();
      evaluations_done = saved_evaluations;
      display.message(
          fmt::format("case {}: resuming after generation {}", case_number, saved_generation - 1));
    } else {
      if (baseline) {
        baseline_case = baseline(config, problem, evaluator, nullptr, report);
      } else {
        try {
          ga_state = algorithm.initialize();
        } catch (const core::BatchStopped&) {  // no state yet: a resume starts the case again
          display.close_line();
          if (!options.quiet)
            spdlog::warn("stopped in generation 0 of case {}; resume with: vssga tune --resume {}",
                         case_number, run_dir.string());
          return 130;
        }
      }
      save();
    }
    // A checkpoint after the generation that finishes the case (so that a stop in the plots
    // resumes there), and otherwise once options.checkpoint_interval (by default
    // kCheckpointInterval) has passed since the last one:
    // a checkpoint holds the whole state, so one per generation would cost about 5 % of a
    // default run. A baseline waits besides for a population's worth of evaluations since its
    // last checkpoint: sea makes one offspring a generation, about 20 000 in a default run.
    // A stop writes one too (below).
    const auto checkpoint_due = [&] {
      if (baseline_case ? baseline_case->finished() : algorithm.finished(ga_state)) return true;
      if (std::chrono::steady_clock::now() - saved_at < options.checkpoint_interval) return false;
      return !baseline_case ||
             current_state().evaluations - saved_evaluations >= ga_config.population;
    };
    while (true) {
      const bool hook = options.stop_after_generation &&
                        current_state().next_generation - 1 >= *options.stop_after_generation;
      if (options.stop.stop_requested() || hook) {
        if (current_state().next_generation != saved_generation) save();
        display.close_line();
        write_history_files(case_dir, current_state(), ga_config.space);
        if (problem.failures() > 0) {
          spdlog::warn("case {}: {} evaluations failed in this session and were given the penalty",
                       case_number, problem.failures());
        }
        if (!options.quiet)
          spdlog::warn(
              "stopped after generation {} of case {}; resume with: vssga tune --resume {}",
              current_state().next_generation - 1, case_number, run_dir.string());
        return 130;
      }
      if (baseline_case ? baseline_case->finished() : algorithm.finished(ga_state)) break;
      if (baseline_case) {
        baseline_case->step(report);
      } else {
        try {
          algorithm.step(ga_state, report);
        } catch (const core::BatchStopped&) {
          continue;  // the state is the one before the step: the stop above checkpoints it
        }
      }
      if (checkpoint_due()) save();
    }
    const ga::GaState& state = current_state();
    const std::vector<std::pair<std::string, std::string>> baseline_info =
        baseline_case ? baseline_case->info() : std::vector<std::pair<std::string, std::string>>{};
    // The live line stays open through the plots: finish_case replaces it with the case's
    // final line, and anything logged meanwhile ends it first (status_line.hpp).
    write_history_files(case_dir, state, ga_config.space);
    // gnuplot is killed on a stop request (and past its time limit), so a signal during the
    // plots is honoured at once.
    const PlotOptions plot_options{options.stop, {}};
    write_tune_plots(case_dir, state, ga_config.space, case_number, plot_options);
    // Tracking of the best gains, for the plots (and the CSV behind them).
    TraceRecorder recorder;
    sim::SimulationWorkspace ws;
    (void)simulator->run(gains_from_point(state.best.x), ws, &recorder);
    (void)write_tracking_report(case_dir, "best_", recorder.samples(),
                                simulator->trajectory().config().plane,
                                fmt::format("case {} best gains", case_number), plot_options);
    if (options.stop.stop_requested()) {
      // Stopped in the plots: the checkpoint (of the finished GA) stays and best.json is not
      // written, so a resume renders the plots and finishes the case.
      if (!options.quiet)
        spdlog::warn("stopped while plotting case {}; resume with: vssga tune --resume {}",
                     case_number, run_dir.string());
      return 130;
    }
    // best.json last: its presence marks the case finished.
    write_best_json(case_dir, state, config, case_number, hash, baseline_info);
    std::filesystem::remove(checkpoint);
    if (problem.failures() > 0) {
      spdlog::warn(
          "case {}: {} evaluations failed (exception or non-finite Ev) and were given "
          "the penalty {}",
          case_number, problem.failures(), sim_config.penalty);
    }
    display.finish_case(fmt::format("case {}: best Ev {:.6f} after {} evaluations ({} cache hits)",
                                    case_number, state.best.result.cost, state.evaluations,
                                    state.cache_hits));
  }
  write_summary(run_dir, config);
  return 0;
}

}  // namespace vssga::app
