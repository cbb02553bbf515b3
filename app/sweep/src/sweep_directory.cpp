#include "vssga/app/sweep/sweep_directory.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "named_filesystem_errors.hpp"
#include "vssga/app/io/csv_text.hpp"
#include "vssga/app/io/file_kind.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/tune/best_record.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

namespace fs = std::filesystem;
using core::InputError;

/// True when `dir` holds only what a sweep killed before writing plan.csv leaves: its lock, its
/// copy of the sweep file, an empty runs/ and temporary files. Such a directory is resumed
/// like an empty one; anything else without a plan.csv is not a sweep's and is refused.
bool killed_before_its_plan(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool leftover = name == layout::kSweepLock || name == layout::kSweepFile ||
                          core::is_temporary_file_name(name) ||
                          (name == layout::kRuns && fs::is_directory(entry.path(), ec) &&
                           fs::is_empty(entry.path(), ec));
    if (!leftover) return false;
  }
  return !ec;
}

/// What differs between two plan.csv texts, for the refusal of a sweep of another plan: the
/// first run that differs, and the run counts when they differ.
std::string plan_difference(const std::string& old_plan, const std::string& new_plan) {
  const std::vector<std::string> a = lines_of(old_plan), b = lines_of(new_plan);
  if (a.empty() || a.front() != b.front()) return "a plan.csv not written by this vssga";
  std::string counts;
  if (a.size() != b.size())
    counts = fmt::format("{} runs there, {} in this sweep file; ", a.size() - 1, b.size() - 1);
  for (std::size_t i = 1; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] == b[i]) continue;
    const std::vector<std::string> x = split_fields(a[i], ','), y = split_fields(b[i], ',');
    if (x.size() == 3 && x[1] == y[1]) {
      return counts + fmt::format(
                          "run {} has another configuration (config hash {} there, {} in this "
                          "sweep file)",
                          x[1], x[2], y[2]);
    }
    return counts + fmt::format("run {} is {} there, {} in this sweep file", i - 1,
                                x.size() > 1 ? x[1] : a[i], y[1]);
  }
  return counts.empty() ? "another plan.csv" : counts.substr(0, counts.size() - 2);
}

/// Removes the temporary run directories (".<id>.vssga-tmp-<pid>") that a merge killed or failed
/// while copying left under runs/. Called under the sweep lock: no live merge owns them.
void remove_temporary_directories(const fs::path& runs) {
  for (const auto& entry : fs::directory_iterator(runs)) {
    if (core::is_temporary_file_name(entry.path().filename().string())) {
      spdlog::debug("sweep: removing the leftover {}", entry.path().string());
      fs::remove_all(entry.path());
    }
  }
}

}  // namespace

SweepDirectory::SweepDirectory(const SweepPlan& plan, const std::string& sweep_text,
                               const fs::path& dir, const std::string& argument, bool force)
    : plan_(plan), dir_(dir) {
  // Everything is checked before anything is written: a refused command leaves an existing
  // directory byte for byte as it was (the lock file excepted, which a sweep directory keeps).
  const fs::path runs = dir_ / layout::kRuns;
  const fs::path plan_path = dir_ / layout::kPlan;
  std::vector<fs::path> discarded;
  std::vector<std::pair<fs::path, std::string>> damaged;  // run directory, why
  named_filesystem_errors(argument, [&] {
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(dir_, ec);
    if (fs::exists(status)) {
      if (!fs::is_directory(fs::status(dir_, ec))) {
        throw InputError(argument, "a directory", fmt::format("\"{}\" is a file", dir_.string()));
      }
      if (!fs::is_empty(dir_, ec) && !fs::exists(plan_path) && !killed_before_its_plan(dir_)) {
        throw InputError(argument, "a new or empty directory, or a sweep directory to resume",
                         fmt::format("\"{}\" (not empty, no plan.csv)", dir_.string()));
      }
    } else if (!fs::create_directories(dir_, ec) || ec) {
      throw InputError(argument, "a directory that can be created",
                       fmt::format("\"{}\" ({})", dir_.string(), ec.message()));
    }
  });
  lock_.emplace(dir_, argument, layout::kSweepLock, "sweep directory");
  named_filesystem_errors(argument, [&] {
    std::error_code ec;
    const fs::file_status runs_status = fs::symlink_status(runs, ec);
    if (fs::exists(runs_status) && !fs::is_directory(runs_status)) {
      throw InputError(argument, "a sweep directory whose runs/ is a directory",
                       fmt::format("\"{}\" is {}", runs.string(), kind_of(runs_status.type())));
    }
    if (fs::exists(fs::symlink_status(plan_path, ec))) {
      const std::string old_plan = read_text_file(plan_path.string(), argument, kMaxRunFileBytes);
      if (old_plan != plan.plan_csv()) {
        if (!force) {
          throw InputError(
              argument,
              "a sweep directory of this plan (or --force to replace its plan and discard the "
              "runs of other configurations)",
              fmt::format("\"{}\" holds a sweep of another plan: {}", dir_.string(),
                          plan_difference(old_plan, plan.plan_csv())));
        }
        spdlog::warn("sweep: {} holds a sweep of another plan ({}): replaced (--force)",
                     dir_.string(), plan_difference(old_plan, plan.plan_csv()));
      }
    }

    progress_.assign(plan.runs.size(), RunProgress::New);
    for (const SweepRun& run : plan.runs) {
      const fs::path run_path = run_dir(run);
      const fs::file_status run_status = fs::symlink_status(run_path, ec);
      if (!fs::exists(run_status)) continue;
      if (!fs::is_directory(run_status)) {
        throw InputError(
            argument, "run directories of this sweep",
            fmt::format("\"{}\" is {}", run_path.string(), kind_of(run_status.type())));
      }
      const fs::path config_path = run_path / layout::kConfig;
      if (fs::exists(config_path) &&
          read_text_file(config_path.string(), argument, kMaxRunFileBytes) != to_toml(run.config)) {
        if (!force) {
          throw InputError(
              argument,
              "run directories of this sweep's configurations (or --force to discard the others)",
              fmt::format("\"{}\" holds a run of another configuration (the sweep file changed?)",
                          run_path.string()));
        }
        discarded.push_back(run_path);
        continue;
      }
      const fs::path case_path = case_dir_of(run_path, run);
      // A run whose case has best.json is finished only when its files are complete and can be
      // read: one that is not (a history.csv removed, a truncated best.json) is damaged, and
      // with no checkpoint left it cannot be finished again; it is removed and run again, never
      // counted as done. Finished also needs its summary (written after best.json): a run
      // killed between the two is run again, which skips its finished case and writes it.
      if (fs::exists(fs::symlink_status(case_path / layout::kBest, ec))) {
        try {
          if (const auto missing = missing_case_file(case_path)) {
            throw InputError(missing->string(), "a file of the finished case", "none");
          }
          const BestRecord best = read_best_record(case_path / layout::kBest, argument);
          if (best.config_hash == run.config_hash) {
            SweepRow row = read_run_row(plan, run, run_path, best);
            if (fs::exists(run_path / layout::kSummaryMarkdown) &&
                fs::exists(run_path / layout::kSummaryCsv)) {
              rows_[run.index] = std::move(row);
              progress_[run.index] = RunProgress::Finished;
              continue;
            }
          }
        } catch (const InputError& e) {
          damaged.emplace_back(run_path, e.what());
          continue;
        }
      }
      if (fs::exists(case_path / layout::kCheckpoint))
        progress_[run.index] = RunProgress::Checkpointed;
    }
  });

  // Writes, from here on only.
  named_filesystem_errors(argument, [&] {
    // Under the lock, a temporary file or directory here is a leftover of a killed sweep or a
    // failed merge (never read).
    (void)core::remove_temporary_files(dir_);
    fs::create_directories(runs);
    remove_temporary_directories(runs);
    for (const fs::path& run_path : discarded) {
      spdlog::warn("sweep: discarding {} (a run of another configuration)", run_path.string());
      fs::remove_all(run_path);
    }
    for (const auto& [run_path, why] : damaged) {
      spdlog::warn("sweep: {} is damaged ({}): removed, run again", run_path.string(), why);
      fs::remove_all(run_path);
    }
    core::write_file_atomically(dir_ / layout::kSweepFile, sweep_text);
    core::write_file_atomically(plan_path, plan.plan_csv());
    for (const auto& entry : fs::directory_iterator(runs)) {
      const std::string name = entry.path().filename().string();
      const bool planned = std::any_of(plan.runs.begin(), plan.runs.end(),
                                       [&name](const SweepRun& r) { return r.id == name; });
      if (!planned)
        spdlog::warn("sweep: {} is not a run of this sweep (kept, left out of the results)",
                     entry.path().string());
    }
    write_results_files(dir_, plan_, rows_);
  });
}

SweepDirectory::~SweepDirectory() = default;

fs::path SweepDirectory::run_dir(const SweepRun& run) const {
  return dir_ / layout::kRuns / run.id;
}

void SweepDirectory::record(const SweepRow& row) {
  const std::lock_guard lock(mutex_);
  rows_[row.index] = row;
  progress_[row.index] = RunProgress::Finished;
  write_results_files(dir_, plan_, rows_);
}

std::map<std::size_t, SweepRow> SweepDirectory::rows() const {
  const std::lock_guard lock(mutex_);
  return rows_;
}

}  // namespace vssga::app
