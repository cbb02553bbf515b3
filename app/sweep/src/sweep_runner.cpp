#include "vssga/app/sweep/sweep_runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "vssga/app/io/count_text.hpp"
#include "vssga/app/io/csv_text.hpp"
#include "vssga/app/io/duration.hpp"
#include "vssga/app/io/numbers.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/simulator.hpp"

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

fs::path case_dir_of(const fs::path& run_dir, const SweepRun& run) {
  return layout::case_dir(run_dir, run.config.cases.front());
}

/// Runs `f`, turning a std::filesystem::filesystem_error (a full disk, a permission, a path of
/// the wrong kind) into core::InputError naming `argument` and the path: an environment fault,
/// exit 2, not the "bug" status with a raw "filesystem error: ..." line.
template <class F>
void named_filesystem_errors(const std::string& argument, F&& f) {
  try {
    f();
  } catch (const fs::filesystem_error& e) {
    throw InputError(argument, "paths that can be read and written",
                     fmt::format("\"{}\" ({})", e.path1().string(), e.code().message()));
  }
}

/// "a regular file", "a symbolic link", "a FIFO", ... for messages.
std::string kind_of(const fs::file_status& status) {
  switch (status.type()) {
    case fs::file_type::regular:
      return "a file";
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::symlink:
      return "a symbolic link";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::block:
    case fs::file_type::character:
      return "a device";
    case fs::file_type::not_found:
      return "missing";
    default:
      return "not a regular file";
  }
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

/// Refuses, by name, anything in a run directory to merge that is not a plain directory or a
/// regular file: a symbolic link (never followed: a link to /etc/passwd would otherwise be
/// copied into OUT as a file), a FIFO (a copy would block), a socket or a device.
void check_mergeable_tree(const fs::path& root) {
  const auto refuse = [](const fs::path& path, const fs::file_status& status) {
    return InputError("DIR",
                      "run directories of directories and regular files only (sweep merge never "
                      "follows symbolic links)",
                      fmt::format("\"{}\" is {}", path.string(), kind_of(status)));
  };
  const fs::file_status root_status = fs::symlink_status(root);
  if (!fs::is_directory(root_status)) throw refuse(root, root_status);
  // recursive_directory_iterator does not follow directory symlinks by default.
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const fs::file_status status = it->symlink_status();
    if (!fs::is_directory(status) && !fs::is_regular_file(status)) throw refuse(it->path(), status);
  }
}

/// Copies the regular file `from` to a new file `to` without following a symbolic link at
/// `from` (O_NOFOLLOW: a link put there after check_mergeable_tree is refused, not read).
void copy_regular_file(const fs::path& from, const fs::path& to) {
  const auto fail = [](const fs::path& path, const char* what) {
    return InputError("DIR", "run files that can be copied",
                      fmt::format("\"{}\" ({}: {})", path.string(), what, std::strerror(errno)));
  };
  const int in = ::open(from.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (in < 0) throw fail(from, "open");
  struct stat st {};
  if (::fstat(in, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(in);
    throw InputError("DIR", "run directories of directories and regular files only",
                     fmt::format("\"{}\" is not a regular file", from.string()));
  }
  const int out = ::open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (out < 0) {
    const InputError error = fail(to, "create");
    ::close(in);
    throw error;
  }
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const ssize_t n = ::read(in, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const InputError error = fail(from, "read");
      ::close(in);
      ::close(out);
      throw error;
    }
    if (n == 0) break;
    for (ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(out, buffer.data() + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) {
        const InputError error = fail(to, "write");
        ::close(in);
        ::close(out);
        throw error;
      }
      done += w;
    }
  }
  ::close(in);
  if (::close(out) != 0) throw fail(to, "close");
}

/// Copies the run directory `from` to the new directory `to`: directories and regular files
/// only, symbolic links never followed (check_mergeable_tree refused them first).
void copy_run_tree(const fs::path& from, const fs::path& to) {
  fs::create_directory(to);
  for (const auto& entry : fs::directory_iterator(from)) {
    const fs::file_status status = entry.symlink_status();
    const fs::path target = to / entry.path().filename();
    if (fs::is_directory(status)) {
      copy_run_tree(entry.path(), target);
    } else if (fs::is_regular_file(status)) {
      copy_regular_file(entry.path(), target);
    } else {
      throw InputError("DIR", "run directories of directories and regular files only",
                       fmt::format("\"{}\" is {}", entry.path().string(), kind_of(status)));
    }
  }
}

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

std::string results_header(const SweepPlan& plan, bool with_wall_time) {
  std::string out = "run_index,run_id";
  for (const std::string& c : plan.columns) out += "," + c;
  out += ",config_hash,best_ev,best_diverged";
  for (const char* kind : {"kv", "kp"}) {
    for (int i = 1; i <= 6; ++i) out += fmt::format(",{}{}", kind, i);
  }
  out +=
      ",last_improvement_generation,generations_to_1pct,generations,evaluations,cache_hits,"
      "diverged_evaluations";
  if (with_wall_time) out += ",wall_time_s";
  return out;
}

SweepRow read_run_row(const SweepPlan& plan, const SweepRun& run, const fs::path& run_dir) {
  if (run.values.size() != plan.columns.size())
    throw std::logic_error("read_run_row: run of another plan");
  const fs::path case_dir = case_dir_of(run_dir, run);
  const fs::path best_path = case_dir / layout::kBest;
  nlohmann::json best;
  try {
    best = nlohmann::json::parse(read_text_file(best_path.string(), "sweep", kMaxRunFileBytes));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(best_path.string(), "a best.json written by vssga tune", e.what());
  }
  // history.csv: best Ev per generation and the diverged evaluations.
  const fs::path history_path = case_dir / layout::kHistory;
  const std::vector<std::string> history =
      lines_of(read_text_file(history_path.string(), "sweep", kMaxRunFileBytes));
  if (history.size() < 2)
    throw InputError(history_path.string(), "a header and generations", "no rows");
  const std::vector<std::string> header = split_fields(history.front(), ',');
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(history_path.string(), "a column " + name, "none");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t best_col = column("best_ev"), diverged_col = column("diverged");
  std::vector<double> best_ev;
  std::size_t diverged = 0;
  for (std::size_t i = 1; i < history.size(); ++i) {
    const std::vector<std::string> f = split_fields(history[i], ',');
    if (f.size() != header.size())
      throw InputError(history_path.string(), "complete rows", history[i]);
    best_ev.push_back(parse_number(f[best_col], history_path.string()));
    diverged += static_cast<std::size_t>(parse_number(f[diverged_col], history_path.string()));
  }
  const double final_best = best_ev.back();
  const double threshold = final_best + 0.01 * std::abs(final_best);
  std::size_t to_1pct = 0;
  while (to_1pct < best_ev.size() && !(best_ev[to_1pct] <= threshold)) ++to_1pct;
  // timing.csv: wall time per generation (after a resume too: the checkpoint keeps it).
  double wall = 0;
  const fs::path timing_path = case_dir / layout::kTiming;
  const std::vector<std::string> timing =
      lines_of(read_text_file(timing_path.string(), "sweep", kMaxRunFileBytes));
  for (std::size_t i = 1; i < timing.size(); ++i) {
    const std::vector<std::string> f = split_fields(timing[i], ',');
    if (f.size() >= 2) wall += parse_number(f[1], timing_path.string());
  }

  try {
    SweepRow row;
    row.index = run.index;
    row.deterministic = fmt::format("{},{}", run.index, run.id);
    for (const std::string& v : run.values) row.deterministic += "," + v;
    row.deterministic +=
        fmt::format(",{},{},{}", best.at("config_hash").get<std::string>(),
                    best.at("Ev").get<double>(), best.at("diverged").get<bool>() ? 1 : 0);
    for (const char* kind : {"kv", "kp"}) {
      for (const double g : best.at(kind).get<std::vector<double>>())
        row.deterministic += fmt::format(",{}", g);
    }
    row.deterministic +=
        fmt::format(",{},{},{},{},{},{}", best.at("found_in_generation").get<int>(), to_1pct,
                    best.at("generations").get<int>(), best.at("evaluations").get<std::size_t>(),
                    best.at("cache_hits").get<std::size_t>(), diverged);
    row.wall_time_s = fmt::format("{:.3f}", wall);
    return row;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(best_path.string(), "a best.json written by vssga tune", e.what());
  }
}

void write_results_files(const fs::path& dir, const SweepPlan& plan,
                         const std::map<std::size_t, SweepRow>& rows) {
  std::string with_wall = results_header(plan, true) + "\n";
  std::string deterministic = results_header(plan, false) + "\n";
  for (const auto& [index, row] : rows) {
    with_wall += row.deterministic + "," + row.wall_time_s + "\n";
    deterministic += row.deterministic + "\n";
  }
  core::write_file_atomically(dir / layout::kResultsDeterministic, deterministic);
  core::write_file_atomically(dir / layout::kResults, with_wall);
}

std::map<std::size_t, SweepRow> read_results_file(const fs::path& path) {
  const std::vector<std::string> lines =
      lines_of(read_text_file(path.string(), "results", kMaxRunFileBytes));
  if (lines.empty() || lines.front().rfind("run_index,", 0) != 0 ||
      lines.front().substr(lines.front().rfind(',') + 1) != "wall_time_s") {
    throw InputError(path.string(), "a results.csv written by vssga sweep", "another header");
  }
  std::map<std::size_t, SweepRow> rows;
  std::map<std::size_t, std::size_t> line_of;  // run index -> line number
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = fmt::format("{}:{}", path.string(), i + 1);
    const auto last = lines[i].rfind(',');
    const auto first = lines[i].find(',');
    if (last == std::string::npos || first == last) {
      throw InputError(where, "a results row", lines[i]);
    }
    const std::string index_text = lines[i].substr(0, first);
    const double index = parse_number(index_text, where + " column run_index");
    if (index < 0 || index != std::floor(index) || index >= static_cast<double>(kMaxSweepRuns)) {
      throw InputError(where + " column run_index",
                       fmt::format("a run index in 0..{}", kMaxSweepRuns - 1), index_text);
    }
    SweepRow row;
    row.index = static_cast<std::size_t>(index);
    row.deterministic = lines[i].substr(0, last);
    row.wall_time_s = lines[i].substr(last + 1);
    if (const auto [it, inserted] = line_of.emplace(row.index, i + 1); !inserted) {
      throw InputError(where + " column run_index", "one row per run",
                       fmt::format("run {} again (line {} too)", row.index, it->second));
    }
    rows[row.index] = row;
  }
  return rows;
}

SweepDirectory::SweepDirectory(const SweepPlan& plan, const std::string& sweep_text,
                               const fs::path& dir, const std::string& argument, bool force)
    : plan_(plan), dir_(dir) {
  // Everything is checked before anything is written: a refused command leaves an existing
  // directory byte for byte as it was (the lock file excepted, which a sweep directory keeps).
  const fs::path runs = dir_ / layout::kRuns;
  const fs::path plan_path = dir_ / layout::kPlan;
  std::vector<fs::path> discarded;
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
                       fmt::format("\"{}\" is {}", runs.string(), kind_of(runs_status)));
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
        throw InputError(argument, "run directories of this sweep",
                         fmt::format("\"{}\" is {}", run_path.string(), kind_of(run_status)));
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
      if (fs::exists(case_path / layout::kBest)) {
        const nlohmann::json best = nlohmann::json::parse(
            read_text_file((case_path / layout::kBest).string(), argument, kMaxRunFileBytes),
            nullptr, false);
        // Finished only with its summary too (written after best.json): a run killed between
        // the two is run again, which skips its finished case and writes the summary.
        if (!best.is_discarded() && best.value("config_hash", std::string()) == run.config_hash &&
            fs::exists(run_path / layout::kSummaryMarkdown) &&
            fs::exists(run_path / layout::kSummaryCsv)) {
          try {
            rows_[run.index] = read_run_row(plan, run, run_path);
            progress_[run.index] = RunProgress::Finished;
            continue;
          } catch (const InputError& e) {
            // Not Finished: the run is done again, and fails there, named, if it still cannot be
            // read; the other runs go on.
            spdlog::warn("sweep: {} cannot be read ({}): run again", run_path.string(), e.what());
          }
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

int execute_sweep_run(const SweepRun& run, const fs::path& run_dir, std::size_t threads,
                      std::optional<int> stop_after_generation, StopToken stop) {
  TuneRunOptions options;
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
      (void)sim::lane_kernel_for(static_cast<int>(run.config.lanes),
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
        const int status = execute_sweep_run(run, run_dir, threads, hook, options.stop);
        if (status != 0) {
          halt.store(true);  // stopped with a checkpoint (signal or test hook)
          continue;
        }
        const SweepRow row = read_run_row(plan, run, run_dir);
        directory.record(row);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
        const std::lock_guard lock(mutex);
        ++done;
        ++outcome.finished;
        busy_s += seconds;
        const nlohmann::json best = nlohmann::json::parse(read_text_file(
            (layout::case_dir(run_dir, run.config.cases.front()) / layout::kBest).string(), "sweep",
            kMaxRunFileBytes));
        outcome.evaluations += best.at("evaluations").get<std::size_t>();
        if (!options.quiet) {
          const double per_run = busy_s / static_cast<double>(done) / static_cast<double>(jobs);
          spdlog::info("sweep [{}/{}] {}: best Ev {:.6g} in {:.1f} s; ETA {}", done, todo.size(),
                       run.id, best.at("Ev").get<double>(), seconds,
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

std::size_t merge_sweeps(const fs::path& out, const std::vector<fs::path>& inputs, bool quiet,
                         bool force) {
  if (inputs.empty()) throw InputError("DIR", "at least one sweep directory to merge", "none");
  std::size_t missing = 0;
  named_filesystem_errors("DIR", [&] {
    const fs::path first_plan = inputs.front() / layout::kSweepFile;
    if (!fs::exists(first_plan)) {
      throw InputError("DIR", "a sweep directory (with sweep.toml)",
                       fmt::format("\"{}\"", inputs.front().string()));
    }
    const std::string sweep_text = read_text_file(first_plan.string(), "DIR", kMaxInputFileBytes);
    const SweepPlan plan = parse_sweep(sweep_text, first_plan.string());
    const std::string plan_text = plan.plan_csv();
    std::map<std::size_t, SweepRow> rows;
    std::map<std::size_t, fs::path> source;
    for (const fs::path& input : inputs) {
      const fs::path plan_path = input / layout::kPlan;
      if (!fs::exists(plan_path)) {
        throw InputError("DIR", "a sweep directory (with plan.csv)",
                         fmt::format("\"{}\"", input.string()));
      }
      if (read_text_file(plan_path.string(), "DIR", kMaxRunFileBytes) != plan_text) {
        throw InputError(
            "DIR",
            fmt::format("directories of one sweep (the plan of {})", inputs.front().string()),
            fmt::format("\"{}\" with another plan.csv", input.string()));
      }
      const fs::path results_path = input / layout::kResults;
      for (const auto& [index, row] : read_results_file(results_path)) {
        if (index >= plan.runs.size()) {
          throw InputError(results_path.string(), "run indices of the plan", std::to_string(index));
        }
        const std::string id_prefix = fmt::format("{},{},", index, plan.runs[index].id);
        if (row.deterministic.rfind(id_prefix, 0) != 0) {
          const std::vector<std::string> fields = split_fields(row.deterministic, ',');
          throw InputError(results_path.string(),
                           fmt::format("run {} named {}", index, plan.runs[index].id),
                           fields.size() > 1 ? fields[1] : row.deterministic);
        }
        if (const auto it = rows.find(index); it != rows.end()) {
          if (it->second.deterministic != row.deterministic) {
            throw InputError(
                fmt::format("run {}", plan.runs[index].id), "the same result in every directory",
                fmt::format("different rows in {} and {}", source[index].string(), input.string()));
          }
          continue;
        }
        rows[index] = row;
        source[index] = input;
      }
    }
    // Every run directory to copy is checked before anything is written into OUT: a symbolic
    // link, a FIFO or a device anywhere in one refuses the merge by name.
    for (const auto& [index, row] : rows) {
      const SweepRun& run = plan.runs[index];
      const fs::path from = source[index] / layout::kRuns / run.id;
      std::error_code ec;
      if (fs::equivalent(from, out / layout::kRuns / run.id, ec)) continue;
      check_mergeable_tree(from);
    }
    {
      // SweepDirectory checks and locks `out` (a sweep of another plan refused without
      // `force`), removes the leftovers of failed merges, and writes sweep.toml and plan.csv.
      SweepDirectory target(plan, sweep_text, out, "OUT", force);
      for (const auto& [index, row] : rows) {
        const SweepRun& run = plan.runs[index];
        const fs::path from = source[index] / layout::kRuns / run.id;
        const fs::path to = target.run_dir(run);
        std::error_code ec;
        if (fs::exists(to) && fs::equivalent(from, to, ec)) {
          target.record(row);
          continue;
        }
        const fs::path temporary = to.parent_path() / core::temporary_name_for(run.id);
        fs::remove_all(temporary);
        try {
          copy_run_tree(from, temporary);
          fs::remove_all(to);
          fs::rename(temporary, to);
        } catch (...) {
          fs::remove_all(temporary, ec);  // a failed copy leaves nothing behind
          throw;
        }
        target.record(row);
      }
      write_results_files(out, plan, rows);
    }
    missing = plan.runs.size() - rows.size();
    if (!quiet) {
      spdlog::info("sweep merge: {} of {} runs from {} directories into {}", rows.size(),
                   plan.runs.size(), inputs.size(), out.string());
    }
    if (missing > 0) {
      std::vector<std::string> ids;
      for (const SweepRun& run : plan.runs) {
        if (!rows.contains(run.index) && ids.size() < 5) ids.push_back(run.id);
      }
      spdlog::warn("sweep merge: {} runs of the plan are not finished in any input (e.g. {})",
                   missing, fmt::join(ids, ", "));
    }
  });
  return missing;
}

}  // namespace vssga::app
