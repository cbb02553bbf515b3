#include "vssga/app/sweep/sweep_runner.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <new>
#include <stdexcept>
#include <thread>
#include <vector>

#include "vssga/app/io/count_text.hpp"
#include "vssga/app/io/duration.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/sweep/sweep_directory.hpp"
#include "vssga/app/sweep/sweep_results.hpp"
#include "vssga/app/tune/best_record.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {
namespace {

namespace fs = std::filesystem;
using core::InputError;

/// Why a run of a sweep failed, and whether it is an environment fault (bad input, a file
/// system error, memory): those make the sweep's error an InputError (exit 2), others a bug.
struct RunFailure {
  std::string message;
  bool environment = true;
};

RunFailure describe_run_failure(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {e.what(), true};
  } catch (const fs::filesystem_error& e) {
    return {fmt::format("\"{}\" ({})", e.path1().string(), e.code().message()), true};
  } catch (const std::bad_alloc&) {
    return {"out of memory (std::bad_alloc: a memory limit such as ulimit -v?)", true};
  } catch (const std::exception& e) {
    return {e.what(), false};
  } catch (...) {
    return {"an unknown exception", false};
  }
}

}  // namespace

int execute_sweep_run(const SweepRun& run, const fs::path& run_dir, std::size_t threads,
                      std::optional<int> stop_after_generation, StopToken stop,
                      core::EvaluationRendezvous* rendezvous) {
  TuneRunOptions options;
  options.rendezvous = rendezvous;
  options.stop = stop;
  options.threads = threads;
  options.quiet = true;
  options.stop_after_generation = stop_after_generation;
  return run_tuning(run.config, run_dir, options);
}

SweepOutcome run_sweep(const SweepPlan& plan, const std::string& sweep_text, const fs::path& dir,
                       const SweepOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Before the directory is touched: a lane width that this CPU cannot run (read from the sweep
  // file, whose parsing does not depend on the machine).
  for (const SweepRun& run : plan.runs) {
    if (options.shard.contains(run.index)) {
      (void)sim::lane_kernel_for(static_cast<int>(run.config.simulation.lanes),
                                 fmt::format("run {}: simulation.lanes", run.id));
    }
  }
  SweepDirectory directory(plan, sweep_text, dir, "--out", options.force);
  SweepOutcome outcome;
  std::vector<const SweepRun*> todo;
  for (const SweepRun& run : plan.runs) {
    if (!options.shard.contains(run.index)) continue;
    ++outcome.selected;
    switch (directory.progress(run.index)) {
      case RunProgress::Finished:
        ++outcome.skipped;
        break;
      case RunProgress::Checkpointed:
        ++outcome.resumed;
        todo.push_back(&run);
        break;
      case RunProgress::New:
        todo.push_back(&run);
        break;
    }
  }
  const std::size_t cores = core::default_thread_count();
  const std::size_t jobs =
      std::max<std::size_t>(1, std::min(options.jobs == 0 ? cores : options.jobs, todo.size()));
  const std::size_t threads =
      options.threads != 0 ? options.threads : std::max<std::size_t>(1, cores / jobs);
  if (!options.quiet) {
    spdlog::info(
        "sweep: {} runs in the plan, {} in shard {}/{}: {} finished earlier, {} to resume, {} new; "
        "{} at a time x {} thread(s); output {}",
        plan.runs.size(), outcome.selected, options.shard.index, options.shard.count,
        outcome.skipped, outcome.resumed, todo.size() - outcome.resumed, jobs, threads,
        dir.string());
  }

  core::EvaluationRendezvous rendezvous;  // outlives the workers, and so every seat
  core::EvaluationRendezvous* const meeting = options.lockstep ? &rendezvous : nullptr;
  // Asked for, not `jobs`: a sweep with few runs left has few in flight whatever it is given.
  const std::size_t asked = options.jobs == 0 ? cores : options.jobs;
  if (options.lockstep && asked < 16 && !options.quiet) {
    spdlog::warn(
        "sweep --lockstep with --jobs {}: a batch holds one point of each waiting run "
        "of a case, so it pays with many (--jobs 32 --threads 2 on two cores; docs/SWEEPS.md)",
        asked);
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> halt{false};
  std::mutex mutex;  // guards the counters and failures below
  std::vector<std::string> failures;
  bool environment_only = true;  // every failure an InputError, file system or memory fault
  std::size_t done = 0;
  double busy_s = 0;
  const auto worker = [&] {
    while (!halt.load() && !options.stop.stop_requested()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const SweepRun& run = *todo[k];
      {
        const std::lock_guard lock(mutex);
        ++outcome.started;
      }
      std::optional<int> hook;
      if (options.stop_run_after_generation &&
          options.stop_run_after_generation->first == run.index) {
        hook = options.stop_run_after_generation->second;
      }
      const auto run_start = std::chrono::steady_clock::now();
      try {
        const fs::path run_dir = directory.run_dir(run);
        const int status = execute_sweep_run(run, run_dir, threads, hook, options.stop, meeting);
        if (status != 0) {
          halt.store(true);  // stopped with a checkpoint (signal or test hook)
          continue;
        }
        const BestRecord best =
            read_best_record(case_dir_of(run_dir, run) / layout::kBest, "sweep");
        const SweepRow row = read_run_row(plan, run, run_dir, best);
        directory.record(row);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
        const std::lock_guard lock(mutex);
        ++done;
        ++outcome.finished;
        busy_s += seconds;
        outcome.evaluations += best.evaluations;
        if (!options.quiet) {
          const double per_run = busy_s / static_cast<double>(done) / static_cast<double>(jobs);
          spdlog::info("sweep [{}/{}] {}: best Ev {:.6g} in {:.1f} s; ETA {}", done, todo.size(),
                       run.id, best.ev, seconds,
                       format_duration(per_run * static_cast<double>(todo.size() - done)));
        }
      } catch (...) {
        // One bad run (a damaged checkpoint, an unreadable file) is reported, named, and the
        // other runs go on: the sweep fails at the end, with every finished run's results.
        const RunFailure failure = describe_run_failure(std::current_exception());
        const std::lock_guard lock(mutex);
        failures.push_back(fmt::format("{}: {}", run.id, failure.message));
        environment_only = environment_only && failure.environment;
        spdlog::error("sweep: run {} failed: {}", run.id, failure.message);
      }
    }
  };
  // A worker thread must not let an exception escape (std::terminate): one thrown while a
  // failure is being recorded (memory exhausted, so the message cannot be built) stops the
  // hand-out of runs and is rethrown here, after the other runs in flight have finished.
  std::atomic<bool> out_of_memory{false};
  const auto guarded_worker = [&] {
    try {
      worker();
    } catch (...) {
      out_of_memory.store(true);
      halt.store(true);
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t j = 0; j < jobs; ++j) pool.emplace_back(guarded_worker);
  }
  if (out_of_memory.load()) throw std::bad_alloc();
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.lockstep_points = rendezvous.points();
  outcome.lockstep_batches = rendezvous.batches();
  if (options.lockstep && !options.quiet && outcome.lockstep_batches > 0) {
    spdlog::info("sweep --lockstep: {} single evaluations in {} batches ({:.2f} points a batch)",
                 outcome.lockstep_points, outcome.lockstep_batches,
                 static_cast<double>(outcome.lockstep_points) /
                     static_cast<double>(outcome.lockstep_batches));
  }
  if (!failures.empty()) {
    const std::string message =
        fmt::format("sweep: {} run(s) failed ({} finished, results written): {}", failures.size(),
                    outcome.finished, fmt::join(failures, "; "));
    if (environment_only) throw InputError(message);
    throw std::runtime_error(message);
  }
  const bool all_done = outcome.skipped + outcome.finished == outcome.selected;
  outcome.status = all_done ? 0 : 130;
  // --quiet silences the progress, not the news that the sweep stopped unfinished.
  if (all_done && !options.quiet) {
    const double rate = outcome.wall_time_s > 0
                            ? static_cast<double>(outcome.evaluations) / outcome.wall_time_s
                            : 0;
    spdlog::info(
        "sweep: {} finished, {} by this command, in {}; {:.1f} evaluations/s; results "
        "in {}",
        count_of(outcome.selected, "run"), outcome.finished, format_duration(outcome.wall_time_s),
        rate, (dir / layout::kResults).string());
  } else if (!all_done) {
    spdlog::warn(
        "sweep: stopped with {} of {} finished (checkpoints written); rerun the same "
        "command to continue",
        outcome.skipped + outcome.finished, count_of(outcome.selected, "run"));
  }
  return outcome;
}

}  // namespace vssga::app
