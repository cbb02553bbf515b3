#pragma once
/// A sweep directory, opened for a sweep or a merge: checked, locked, its plan written and the
/// state of every run of the plan known.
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
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/sweep/sweep_results.hpp"
#include "vssga/app/sweep/sweep_spec.hpp"

namespace vssga::app {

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

}  // namespace vssga::app
