// The MPI sweep: rank 0 coordinates, ranks 1..N-1 run. See sweep_mpi.hpp for the contract.
#include "vssga/app/sweep/sweep_mpi.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <mpi.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <memory>
#include <new>
#include <stdexcept>
#include <thread>

#include "vssga/app/io/count_text.hpp"
#include "vssga/app/io/csv_text.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/sweep/sweep_directory.hpp"
#include "vssga/app/sweep/sweep_results.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

namespace fs = std::filesystem;

/// Worker -> rank 0: "ready" (empty payload) or a finished run's report.
constexpr int kTagReport = 1;
/// Rank 0 -> worker: the index of the run to do.
constexpr int kTagWork = 2;
/// Rank 0 -> worker: no more work.
constexpr int kTagStop = 3;
/// Separates the fields of a report (never in a results row or an id).
constexpr char kSeparator = '\x1f';

/// MPI_Init_thread on construction, MPI_Finalize on destruction. Only the main thread calls
/// MPI (the TBB and run threads never do): MPI_THREAD_FUNNELED.
class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

void send_text(const std::string& text, int destination, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, destination, tag, MPI_COMM_WORLD);
}

std::string receive_text(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == kSeparator) c = ' ';
  }
  return text;
}

/// Broadcasts a string from rank 0.
void broadcast_text(std::string& text, int rank) {
  unsigned long long size = text.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  if (rank != 0) text.assign(static_cast<std::size_t>(size), '\0');
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
}

void worker(const SweepPlan& plan, const fs::path& dir, const SweepOptions& options) {
  const std::size_t threads = options.threads != 0 ? options.threads : core::default_thread_count();
  send_text("", 0, kTagReport);
  for (;;) {
    unsigned long long index = 0;
    MPI_Status status;
    MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kTagStop) return;
    const SweepRun& run = plan.runs.at(static_cast<std::size_t>(index));
    const fs::path run_dir = dir / layout::kRuns / run.id;
    std::string report;
    try {
      std::optional<int> hook;
      if (options.stop_run_after_generation &&
          options.stop_run_after_generation->first == run.index) {
        hook = options.stop_run_after_generation->second;
      }
      const int code = execute_sweep_run(run, run_dir, threads, hook, options.stop);
      if (code == 0) {
        const SweepRow row = read_run_row(plan, run, run_dir);
        report = fmt::format("{}{}0{}{}{}{}", index, kSeparator, kSeparator, row.deterministic,
                             kSeparator, row.wall_time_s);
      } else {
        report = fmt::format("{}{}{}", index, kSeparator, code);
      }
    } catch (const std::exception& e) {
      // Code 2: an environment fault (bad input, file system, memory); 1: anything else.
      const bool environment = dynamic_cast<const core::InputError*>(&e) != nullptr ||
                               dynamic_cast<const fs::filesystem_error*>(&e) != nullptr ||
                               dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
      report = fmt::format("{}{}{}{}{}{}{}", index, kSeparator, environment ? 2 : 1, kSeparator,
                           kSeparator, kSeparator, one_line(e.what()));
    }
    send_text(report, 0, kTagReport);
  }
}

int coordinate(const SweepPlan& plan, SweepDirectory& directory, const SweepOptions& options,
               int workers) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::size_t> todo;
  std::size_t selected = 0, skipped = 0, resumed = 0;
  for (const SweepRun& run : plan.runs) {
    if (!options.shard.contains(run.index)) continue;
    ++selected;
    if (directory.progress(run.index) == RunProgress::Finished) {
      ++skipped;
      continue;
    }
    if (directory.progress(run.index) == RunProgress::Checkpointed) ++resumed;
    todo.push_back(run.index);
  }
  if (!options.quiet) {
    spdlog::info(
        "sweep (MPI, {} workers): {} runs in the plan, {} in shard {}/{}: {} finished earlier, {} "
        "to "
        "resume, {} new; output {}",
        workers, plan.runs.size(), selected, options.shard.index, options.shard.count, skipped,
        resumed, todo.size() - resumed, directory.path().string());
  }
  std::size_t next = 0, finished = 0;
  int live = workers;
  bool halt = false;
  std::vector<std::string> failures;
  bool environment_only = true;  // every failure an environment fault (code 2)
  while (live > 0) {
    int flag = 0;
    MPI_Status probed;
    // Poll with a sleep rather than a blocking receive: Open MPI busy-waits in MPI_Recv, and
    // rank 0 would take a core from the workers.
    MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &probed);
    if (flag == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    const std::string report = receive_text(probed);
    if (!report.empty()) {
      const std::vector<std::string> f = split_fields(report, kSeparator);
      const std::size_t index = std::stoull(f.at(0));
      const int code = std::stoi(f.at(1));
      const SweepRun& run = plan.runs.at(index);
      if (code == 0 && f.size() == 4) {
        try {
          directory.record(SweepRow{index, f[2], f[3]});
          ++finished;
          if (!options.quiet) {
            spdlog::info("sweep [{}/{}] {} (rank {}): done in {} s", finished, todo.size(), run.id,
                         probed.MPI_SOURCE, f[3]);
          }
        } catch (const std::exception& e) {
          failures.push_back(fmt::format("{}: {}", run.id, e.what()));
          spdlog::error("sweep: run {} failed: {}", run.id, e.what());
        }
      } else if (code == 130) {
        halt = true;  // stopped with a checkpoint
      } else {
        environment_only = environment_only && code == 2;
        failures.push_back(
            fmt::format("{} (rank {}): {}", run.id, probed.MPI_SOURCE, f.size() > 4 ? f[4] : "?"));
        spdlog::error("sweep: run {} failed on rank {}: {}", run.id, probed.MPI_SOURCE,
                      f.size() > 4 ? f[4] : "?");
        // One bad run is reported and the others still run (as in the serial sweep).
      }
    }
    if (options.stop.stop_requested()) halt = true;
    if (!halt && next < todo.size()) {
      const unsigned long long index = todo[next++];
      MPI_Send(&index, 1, MPI_UNSIGNED_LONG_LONG, probed.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
    } else {
      const unsigned long long none = 0;
      MPI_Send(&none, 1, MPI_UNSIGNED_LONG_LONG, probed.MPI_SOURCE, kTagStop, MPI_COMM_WORLD);
      --live;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!failures.empty()) {
    // As the serial sweep: exit 2 when every failure is an environment fault, else 1.
    const std::string message =
        fmt::format("sweep: {} run(s) failed ({} finished, results written): {}", failures.size(),
                    finished, fmt::join(failures, "; "));
    if (environment_only) throw core::InputError(message);
    throw std::runtime_error(message);
  }
  const bool all_done = skipped + finished == selected;
  // --quiet silences the progress, not the news that the sweep stopped unfinished.
  if (all_done && !options.quiet) {
    spdlog::info("sweep: {} finished, {} by this command, in {:.1f} s; results in {}",
                 count_of(selected, "run"), finished, wall,
                 (directory.path() / layout::kResults).string());
  } else if (!all_done) {
    spdlog::warn(
        "sweep: stopped with {} of {} finished (checkpoints written); rerun the same "
        "command to continue",
        skipped + finished, count_of(selected, "run"));
  }
  return all_done ? 0 : 130;
}

}  // namespace

int run_sweep_mpi(const std::string& sweep_path, const fs::path& dir, const SweepOptions& options) {
  if (options.jobs > 1) {
    throw core::InputError("--jobs",
                           "1 under MPI (each worker runs one run at a time; start more ranks)",
                           std::to_string(options.jobs));
  }
  MpiSession mpi;
  std::string text;
  std::unique_ptr<SweepPlan> plan;
  std::unique_ptr<SweepDirectory> directory;
  std::exception_ptr error;
  int ok = 1;
  if (mpi.rank() == 0) {
    try {
      text = read_text_file(sweep_path, "--config", kMaxInputFileBytes);
      plan = std::make_unique<SweepPlan>(parse_sweep(text, sweep_path));
      if (mpi.size() > 1)
        directory = std::make_unique<SweepDirectory>(*plan, text, dir, "--out", options.force);
    } catch (...) {
      error = std::current_exception();
      ok = 0;
    }
  }
  if (mpi.size() == 1) {
    if (error) std::rethrow_exception(error);
    return run_sweep(*plan, text, dir, options).status;
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (ok == 0) {
    if (error) std::rethrow_exception(error);
    return 2;  // rank 0 reports the error
  }
  broadcast_text(text, mpi.rank());
  if (mpi.rank() != 0) {
    // Same text, same parser: the same plan as rank 0's, which already validated it.
    const SweepPlan worker_plan = parse_sweep(text, sweep_path);
    worker(worker_plan, dir, options);
    return 0;
  }
  return coordinate(*plan, *directory, options, mpi.size() - 1);
}

}  // namespace vssga::app
