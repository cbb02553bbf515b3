#include "vssga/app/tune/tune_runner.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>
#include <utility>

#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/plot/tracking_report.hpp"
#include "vssga/app/tune/algorithm_choice.hpp"
#include "vssga/app/tune/best_record.hpp"
#include "vssga/app/tune/case_loop.hpp"
#include "vssga/app/tune/case_simulator.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/app/tune/progress_display.hpp"
#include "vssga/app/tune/scenario_evaluation.hpp"
#include "vssga/app/tune/tune_outputs.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {
namespace {

/// A finished case's best.json must come from this configuration; anything else in the
/// directory (an edited config.toml, a copied case) would be silently mixed in otherwise. Its
/// other files must be there too: a case without its history is never counted as done (there
/// is no checkpoint left to write it from), it is refused naming the file.
void check_finished_case(const std::filesystem::path& best_path, const std::string& hash) {
  const std::string found = read_best_record(best_path, "--resume").config_hash;
  if (found != hash) {
    throw core::InputError(best_path.string(),
                           fmt::format("a case of this configuration (hash {})", hash),
                           fmt::format("hash {}", found));
  }
  const std::filesystem::path case_dir = best_path.parent_path();
  if (const auto missing = missing_case_file(case_dir)) {
    throw core::InputError(
        missing->string(), "a file of the finished case (its best.json is there)",
        fmt::format("none: the case is damaged; remove the directory \"{}\" to run it again",
                    case_dir.string()));
  }
}

/// A checkpoint of the VSS-GA holds no baseline state, one of a baseline does (the plugin then
/// checks that it is its algorithm's). The configuration hash tells them apart already; this
/// names the mix-up when a file was put together by hand.
void check_checkpoint_kind(const CheckpointContents& contents, const TuneConfig& config,
                           const std::string& file) {
  if (is_baseline(config) && contents.baseline_state.empty()) {
    throw core::InputError(
        file, fmt::format("the state of a {} run (a \"baseline\" field)", config.ga.algorithm),
        "a VSS-GA checkpoint (no \"baseline\" field)");
  }
  if (!is_baseline(config) && !contents.baseline_state.empty()) {
    throw core::InputError(file, "a VSS-GA checkpoint",
                           "the state of a pagmo baseline (a \"baseline\" field)");
  }
}

/// The files of one case in a run directory: its checkpoint, kept current while the case runs,
/// and its outputs once it finished (best.json last: its presence marks the case finished).
class CaseDirectory final : public CaseRecorder {
 public:
  CaseDirectory(const TuneConfig& config, const std::filesystem::path& run_dir, int case_number,
                const std::string& hash, const TuneRunOptions& options, ProgressDisplay& display)
      : config_(config),
        run_dir_(run_dir),
        case_dir_(layout::case_dir(run_dir, case_number)),
        checkpoint_(case_dir_ / layout::kCheckpoint),
        owner_{hash, case_number},
        options_(options),
        display_(display),
        original_(make_ga_config(config).space),
        unit_(work_unit(config)),
        validation_(config, options.lanes.value_or(static_cast<int>(config.simulation.lanes))) {}

  std::optional<ResumePoint> resume_point() override {
    if (!std::filesystem::exists(checkpoint_)) return std::nullopt;
    ResumePoint point{read_checkpoint_contents(checkpoint_, owner_),
                      fmt::format("checkpoint {}", checkpoint_.string())};
    check_checkpoint_kind(point.contents, config_, point.name);
    return point;
  }

  void started(const TuningCase& tuning_case, bool resumed) override {
    if (!resumed) {
      save(tuning_case);
      return;
    }
    // What the checkpoint on disk holds: the state before generation `saved_generation_`.
    saved_generation_ = tuning_case.state().next_generation;
    saved_evaluations_ = tuning_case.state().evaluations;
    saved_at_ = std::chrono::steady_clock::now();
    display_.message(fmt::format("{}: resuming after generation {}",
                                 layout::case_label(owner_.case_number), saved_generation_ - 1));
  }

  // A checkpoint after the generation that finishes the case (so that a stop in the plots
  // resumes there), and otherwise once options.checkpoint_interval (by default
  // kCheckpointInterval) and ten times the last write's time have passed since the last one
  // (checkpoint_due): a checkpoint holds the whole state, so one per generation would cost
  // about 5 % of a default run, and one every 2 s of a run whose cache grows large bytes that
  // grow with the square of the run. A case that counts evaluations
  // (WorkUnit) waits besides for a population's worth of them since its last checkpoint: sea
  // makes one offspring a generation, about 20 000 in a default run. A stop writes one too.
  void stepped(const TuningCase& tuning_case) override {
    const bool due = [&] {
      if (tuning_case.finished()) return true;
      if (!checkpoint_due(std::chrono::steady_clock::now() - saved_at_, save_took_,
                          options_.checkpoint_interval))
        return false;
      return unit_ == WorkUnit::Generation ||
             tuning_case.state().evaluations - saved_evaluations_ >=
                 static_cast<std::size_t>(config_.ga.population);
    }();
    if (due) save(tuning_case);
  }

  void stopped_before_start() override {
    if (!options_.quiet)
      spdlog::warn("stopped in generation 0 of {}; resume with: vssga tune --resume {}",
                   layout::case_label(owner_.case_number), run_dir_.string());
  }

  void stopped(const TuningCase& tuning_case, std::size_t failures) override {
    const ga::GaState& state = tuning_case.state();
    if (state.next_generation != saved_generation_) save(tuning_case);
    write_history_files(case_dir_, state, original_, validation_.column(state));
    if (failures > 0) {
      spdlog::warn("{}: {} evaluations failed in this session and were given the penalty",
                   layout::case_label(owner_.case_number), failures);
    }
    if (!options_.quiet)
      spdlog::warn("stopped after generation {} of {}; resume with: vssga tune --resume {}",
                   state.next_generation - 1, layout::case_label(owner_.case_number),
                   run_dir_.string());
  }

  bool finished(const TuningCase& tuning_case, const sim::Simulator& simulator) override {
    const ga::GaState& state = tuning_case.state();
    write_history_files(case_dir_, state, original_, validation_.column(state));
    // gnuplot is killed on a stop request (and past its time limit), so a signal during the
    // plots is honoured at once.
    const PlotOptions plot_options{options_.stop, {}};
    write_tune_plots(case_dir_, state, original_, owner_.case_number, plot_options,
                     validation_.column(state));
    // Tracking of the best gains, for the plots (and the CSV behind them).
    TraceRecorder recorder;
    sim::SimulationWorkspace ws;
    const sim::SimulationOutcome best_outcome =
        simulator.run(gains_from_point(state.best.x), ws, &recorder);
    (void)write_tracking_report(
        case_dir_, "best_", recorder.samples(), simulator.trajectory().config().plane,
        fmt::format("{} best gains", layout::case_label(owner_.case_number)), plot_options,
        tracking_servo(simulator.config()));
    if (options_.stop.stop_requested()) {
      // Stopped in the plots: the checkpoint (of the finished case) stays and best.json is not
      // written, so a resume renders the plots and finishes the case.
      if (!options_.quiet)
        spdlog::warn("stopped while plotting {}; resume with: vssga tune --resume {}",
                     layout::case_label(owner_.case_number), run_dir_.string());
      return false;
    }
    // best.json last: its presence marks the case finished.
    write_best_json(case_dir_, state, config_, owner_.case_number, owner_.config_hash,
                    tuning_case.info(), &best_outcome, scenario_ev(config_, state.best.x),
                    validation_.of(state.best.x));
    std::filesystem::remove(checkpoint_);
    return true;
  }

 private:
  void save(const TuningCase& tuning_case) {
    const ga::GaState& s = tuning_case.state();
    const auto start = std::chrono::steady_clock::now();
    write_checkpoint(checkpoint_, s, owner_, tuning_case.saved_state());
    saved_generation_ = s.next_generation;
    saved_evaluations_ = s.evaluations;
    saved_at_ = std::chrono::steady_clock::now();
    save_took_ = saved_at_ - start;
  }

  const TuneConfig& config_;
  const std::filesystem::path& run_dir_;
  const std::filesystem::path case_dir_, checkpoint_;
  const CheckpointOwner owner_;
  const TuneRunOptions& options_;
  ProgressDisplay& display_;
  const ga::SearchSpace original_;
  const WorkUnit unit_;
  ValidationColumn validation_;
  int saved_generation_ = 0;
  std::size_t saved_evaluations_ = 0;
  std::chrono::steady_clock::time_point saved_at_;
  std::chrono::nanoseconds save_took_{0};  // how long the last checkpoint's write took
};

/// An in-memory run's cases: the final state of each, nothing written.
class CaseStates final : public CaseRecorder {
 public:
  CaseStates(int case_number, std::vector<TunedCase>& cases)
      : case_number_(case_number), cases_(cases) {}
  std::optional<ResumePoint> resume_point() override { return std::nullopt; }
  void started(const TuningCase&, bool) override {}
  void stepped(const TuningCase&) override {}
  void stopped(const TuningCase&, std::size_t) override {}
  void stopped_before_start() override {}
  bool finished(const TuningCase& tuning_case, const sim::Simulator&) override {
    cases_.push_back({case_number_, tuning_case.state()});
    return true;
  }

 private:
  int case_number_;
  std::vector<TunedCase>& cases_;
};

/// What every run checks before it writes anything: a lane width this CPU cannot run, and a
/// build or installation without the baselines, are refused. Returns the lane width.
int check_run_can_start(const TuneConfig& config, const TuneRunOptions& options) {
  const int lanes = run_lanes(config, options.lanes, "lanes");
  if (is_baseline(config)) (void)require_baseline_starter();
  return lanes;
}

/// Case `tuned_cases(config)[case_index]` of a run with `options`.
CaseRun case_run(const TuneConfig& config, const sim::RobotModel& robot,
                 const TuneRunOptions& options, int lanes, std::size_t case_index,
                 ProgressDisplay& display) {
  const std::vector<int> cases = tuned_cases(config);
  return {config,
          robot,
          cases[case_index],
          cases.size() - case_index - 1,
          options.threads == 0 ? core::default_thread_count() : options.threads,
          lanes,
          options.stop,
          options.stop_after_generation,
          display,
          options.rendezvous};
}

}  // namespace

std::optional<std::filesystem::path> missing_case_file(const std::filesystem::path& case_dir) {
  // best_trajectory.csv is left out with the plots it feeds: it is regenerated from best.json's
  // gains, and the studies under docs/study/ do not keep it (their .gitignore), so that a
  // committed sweep stays finished in a clone.
  for (const char* name : {layout::kHistory, layout::kTransitions, layout::kTiming}) {
    std::error_code ec;
    const std::filesystem::path path = case_dir / name;
    if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(path, ec))) return path;
  }
  return std::nullopt;
}

int run_lanes(const TuneConfig& config, std::optional<int> lanes, std::string_view option) {
  const int width = lanes.value_or(static_cast<int>(config.simulation.lanes));
  (void)sim::lane_kernel_for(width, lanes ? option : "simulation.lanes");
  return width;
}

int run_tuning(const TuneConfig& config, const std::filesystem::path& run_dir,
               const TuneRunOptions& options) {
  const std::string hash = config_hash(config);
  const int lanes = check_run_can_start(config, options);
  std::filesystem::create_directories(run_dir);
  // One process per run directory; under the lock, any temporary file is a leftover of a
  // killed run (never read: only complete files are renamed into place) and is removed.
  const DirectoryLock lock(run_dir, "run directory", layout::kLock, "run directory");
  core::remove_temporary_files(run_dir);
  // Everything is checked before anything is written: a run directory that holds another
  // configuration's results or checkpoints is refused as it is (--force, an edited
  // config.toml on --resume), so the stopped run stays resumable.
  const std::vector<int> cases = tuned_cases(config);
  for (const int case_number : cases) {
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
  const sim::RobotModel robot = tuning_robot(config);
  ProgressDisplay display(stderr, options.quiet);
  for (std::size_t case_index = 0; case_index < cases.size(); ++case_index) {
    const int case_number = cases[case_index];
    const std::filesystem::path case_dir = layout::case_dir(run_dir, case_number);
    std::filesystem::create_directories(case_dir);
    core::remove_temporary_files(case_dir);
    if (std::filesystem::exists(case_dir / layout::kBest)) {
      check_finished_case(case_dir / layout::kBest, hash);
      // Killed between best.json and the removal of the checkpoint: finish that step.
      std::filesystem::remove(case_dir / layout::kCheckpoint);
      display.message(
          fmt::format("{}: already finished, skipped", layout::case_label(case_number)));
      continue;
    }
    CaseDirectory files(config, run_dir, case_number, hash, options, display);
    if (run_case(case_run(config, robot, options, lanes, case_index, display), files) ==
        CaseEnd::Stopped)
      return 130;
  }
  write_summary(run_dir, config);
  return 0;
}

InMemoryTuning run_tuning_in_memory(const TuneConfig& config, const TuneRunOptions& options) {
  const int lanes = check_run_can_start(config, options);
  const sim::RobotModel robot = tuning_robot(config);
  ProgressDisplay display(stderr, options.quiet);
  InMemoryTuning result;
  const std::vector<int> cases = tuned_cases(config);
  for (std::size_t case_index = 0; case_index < cases.size(); ++case_index) {
    CaseStates states(cases[case_index], result.cases);
    if (run_case(case_run(config, robot, options, lanes, case_index, display), states) ==
        CaseEnd::Stopped) {
      result.stopped = true;
      return result;
    }
  }
  return result;
}

}  // namespace vssga::app
