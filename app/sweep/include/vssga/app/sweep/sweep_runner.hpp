#pragma once
/// Runs the runs of a sweep plan into a sweep directory (sweep_directory.hpp) and keeps its
/// results files (sweep_results.hpp) current.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "vssga/app/io/stop_token.hpp"
#include "vssga/app/sweep/sweep_spec.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"

namespace vssga::app {

struct SweepOptions {
  /// Runs in flight at once (0: one per core, at most the runs to do).
  std::size_t jobs = 0;
  /// Evaluator threads per run (0: the cores divided among the runs in flight, at least 1).
  std::size_t threads = 0;
  Shard shard;
  bool quiet = false;
  /// Remove run directories that hold a run of another configuration.
  bool force = false;
  /// Test hook: stop run `first` (as on SIGINT, with a checkpoint) after generation `second`.
  std::optional<std::pair<std::size_t, int>> stop_run_after_generation;
  /// Polled between generations of every run in flight and before a run starts: the runs in
  /// flight checkpoint and the sweep returns 130.
  StopToken stop;
  /// `--lockstep`: the pagmo runs in flight that ask for one point at a time (de, sade, sga,
  /// cmaes, xnes) and evaluate the same function (a case's evaluation_key) wait for each other
  /// and have their points evaluated together in SIMD lanes (core::EvaluationRendezvous). The
  /// same bits as without; worth it with many jobs (--jobs 32 --threads 2 on two cores: a
  /// batch is the points of the runs of one case).
  bool lockstep = false;
};

struct SweepOutcome {
  /// 0: every selected run finished; 130: stopped by a signal with checkpoints written.
  int status = 0;
  std::size_t selected = 0, skipped = 0, resumed = 0, started = 0, finished = 0;
  /// Evaluations of the runs finished by this invocation, and its wall time.
  std::size_t evaluations = 0;
  double wall_time_s = 0;
  /// With lockstep: the single points evaluated at the rendezvous, and in how many batches.
  std::size_t lockstep_points = 0, lockstep_batches = 0;
};

/// Runs one run of the plan into `run_dir` (quiet, resuming from its checkpoint), its single
/// evaluations at `rendezvous` when one is given; returns run_tuning's status.
int execute_sweep_run(const SweepRun& run, const std::filesystem::path& run_dir,
                      std::size_t threads, std::optional<int> stop_after_generation, StopToken stop,
                      core::EvaluationRendezvous* rendezvous = nullptr);

/// Runs the selected runs of `plan` that are not finished, `options.jobs` at a time. A run
/// that fails (a damaged checkpoint, an unreadable file, memory) is reported by name and the
/// others still run; then it throws, naming every failed run (results of the others written):
/// core::InputError when every failure is an environment fault (bad input, file system,
/// memory), std::runtime_error otherwise; core::InputError as SweepDirectory.
SweepOutcome run_sweep(const SweepPlan& plan, const std::string& sweep_text,
                       const std::filesystem::path& dir, const SweepOptions& options);

}  // namespace vssga::app
