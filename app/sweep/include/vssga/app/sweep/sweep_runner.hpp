#pragma once
/// Runs the runs of a sweep plan into a sweep directory and keeps its results file current.
///
/// Layout of a sweep directory:
///   sweep.toml                  the sweep file as given
///   plan.csv                    run_index,run_id,config_hash of every run of the plan
///   runs/<id>/                  one `vssga tune` run directory of one case (config.toml,
///                               case<N>/history.csv, best.json, checkpoint.vck while running)
///   results.csv                 one row per finished run, sorted by run index; the last
///                               column, wall_time_s, is the only non-deterministic value
///   results_deterministic.csv   the same without wall_time_s: identical for a serial,
///                               sharded-and-merged or MPI sweep of the same plan
///   .sweep.lock                 held (flock) while a sweep writes the directory

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/io/stop_token.hpp"
#include "vssga/app/sweep/sweep_spec.hpp"
#include "vssga/app/tune/best_record.hpp"

namespace vssga::app {

/// One results.csv row: the deterministic fields and the wall time, as CSV text.
struct SweepRow {
  std::size_t index = 0;
  std::string deterministic;  ///< every column but wall_time_s, comma-separated
  std::string wall_time_s;
  friend bool operator==(const SweepRow&, const SweepRow&) = default;
};

/// The header of results.csv (`with_wall_time`) or results_deterministic.csv.
[[nodiscard]] std::string results_header(const SweepPlan& plan, bool with_wall_time);

/// The row of a finished run, read from its directory (best.json, history.csv, timing.csv).
/// Throws core::InputError naming the file when one is missing or malformed.
[[nodiscard]] SweepRow read_run_row(const SweepPlan& plan, const SweepRun& run,
                                    const std::filesystem::path& run_dir);
/// read_run_row of a run whose best.json is `best`, already read (history.csv and timing.csv
/// are read from `run_dir`).
[[nodiscard]] SweepRow read_run_row(const SweepPlan& plan, const SweepRun& run,
                                    const std::filesystem::path& run_dir, const BestRecord& best);

/// Writes results.csv and results_deterministic.csv of `rows` (sorted by index) atomically.
void write_results_files(const std::filesystem::path& dir, const SweepPlan& plan,
                         const std::map<std::size_t, SweepRow>& rows);

/// Reads a results.csv written by write_results_files (InputError naming the file).
[[nodiscard]] std::map<std::size_t, SweepRow> read_results_file(const std::filesystem::path& path);

/// Where a run of the plan stands in a sweep directory.
enum class RunProgress { New, Checkpointed, Finished };

/// An open sweep directory: created or checked, locked against a second sweep process, with
/// sweep.toml and plan.csv written and the state of every run of the plan known.
/// record() is thread-safe.
class SweepDirectory {
 public:
  /// Throws core::InputError naming `argument` for a directory that is neither new, empty nor
  /// a sweep directory, one locked by another sweep, one whose runs/ is not a directory, or
  /// (unless `force`) a sweep of another plan (plan.csv differs) or a run directory holding a
  /// run of another configuration; with `force` the plan is replaced and such run directories
  /// removed. Everything is checked before anything is written: a refused directory is left
  /// as it was. A finished run whose files cannot be read is not Finished (run again, and
  /// reported there). File system errors are InputErrors naming the path.
  SweepDirectory(const SweepPlan& plan, const std::string& sweep_text,
                 const std::filesystem::path& dir, const std::string& argument, bool force);
  ~SweepDirectory();
  SweepDirectory(const SweepDirectory&) = delete;
  SweepDirectory& operator=(const SweepDirectory&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }
  [[nodiscard]] std::filesystem::path run_dir(const SweepRun& run) const;
  [[nodiscard]] RunProgress progress(std::size_t index) const { return progress_.at(index); }

  /// Adds a finished run's row and rewrites the results files.
  void record(const SweepRow& row);
  /// Rows of every finished run so far.
  [[nodiscard]] std::map<std::size_t, SweepRow> rows() const;

 private:
  const SweepPlan& plan_;
  std::filesystem::path dir_;
  /// Held from the directory checks on; released also when the constructor throws.
  std::optional<DirectoryLock> lock_;
  std::vector<RunProgress> progress_;
  mutable std::mutex mutex_;
  std::map<std::size_t, SweepRow> rows_;
};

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
};

struct SweepOutcome {
  /// 0: every selected run finished; 130: stopped by a signal with checkpoints written.
  int status = 0;
  std::size_t selected = 0, skipped = 0, resumed = 0, started = 0, finished = 0;
  /// Evaluations of the runs finished by this invocation, and its wall time.
  std::size_t evaluations = 0;
  double wall_time_s = 0;
};

/// Runs one run of the plan into `run_dir` (quiet, resuming from its checkpoint); returns
/// run_tuning's status.
int execute_sweep_run(const SweepRun& run, const std::filesystem::path& run_dir,
                      std::size_t threads, std::optional<int> stop_after_generation,
                      StopToken stop);

/// Runs the selected runs of `plan` that are not finished, `options.jobs` at a time. A run
/// that fails (a damaged checkpoint, an unreadable file, memory) is reported by name and the
/// others still run; then it throws, naming every failed run (results of the others written):
/// core::InputError when every failure is an environment fault (bad input, file system,
/// memory), std::runtime_error otherwise; core::InputError as SweepDirectory.
SweepOutcome run_sweep(const SweepPlan& plan, const std::string& sweep_text,
                       const std::filesystem::path& dir, const SweepOptions& options);

/// `vssga sweep merge`: the union of the results (and run directories) of `inputs`, which
/// must hold the same plan, written into `out` as one sweep directory. Returns the number of
/// runs of the plan that none of the inputs finished.
/// Everything is checked before anything is written into `out`: the inputs' plans and results,
/// every run directory to copy (directories and regular files only: a symbolic link, FIFO,
/// socket or device is refused by name, never followed or read), and `out` itself (a sweep of
/// another plan is refused unless `force`). A copy that fails leaves no temporary directory;
/// leftovers of killed merges are removed under the lock. Throws core::InputError for all of
/// these, and for file system errors (naming the path).
std::size_t merge_sweeps(const std::filesystem::path& out,
                         const std::vector<std::filesystem::path>& inputs, bool quiet,
                         bool force = false);

}  // namespace vssga::app
