#include "vssga/app/sweep/sweep_runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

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
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto last = lines[i].rfind(',');
    const auto first = lines[i].find(',');
    if (last == std::string::npos || first == last) {
      throw InputError(fmt::format("{}:{}", path.string(), i + 1), "a results row", lines[i]);
    }
    SweepRow row;
    row.index = static_cast<std::size_t>(parse_number(lines[i].substr(0, first), path.string()));
    row.deterministic = lines[i].substr(0, last);
    row.wall_time_s = lines[i].substr(last + 1);
    rows[row.index] = row;
  }
  return rows;
}

SweepDirectory::SweepDirectory(const SweepPlan& plan, const std::string& sweep_text,
                               const fs::path& dir, const std::string& argument, bool force)
    : plan_(plan), dir_(dir) {
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) {
      throw InputError(argument, "a directory", fmt::format("\"{}\" is a file", dir_.string()));
    }
    if (!fs::is_empty(dir_, ec) && !fs::exists(dir_ / layout::kPlan) &&
        !killed_before_its_plan(dir_)) {
      throw InputError(argument, "a new or empty directory, or a sweep directory to resume",
                       fmt::format("\"{}\" (not empty, no plan.csv)", dir_.string()));
    }
  } else if (!fs::create_directories(dir_, ec) || ec) {
    throw InputError(argument, "a directory that can be created",
                     fmt::format("\"{}\" ({})", dir_.string(), ec.message()));
  }
  lock_.emplace(dir_, argument, layout::kSweepLock, "sweep directory");
  // Under the lock, a temporary file here is a leftover of a killed sweep (never read).
  (void)core::remove_temporary_files(dir_);
  fs::create_directories(dir_ / layout::kRuns);
  core::write_file_atomically(dir_ / layout::kSweepFile, sweep_text);
  core::write_file_atomically(dir_ / layout::kPlan, plan.plan_csv());

  progress_.assign(plan.runs.size(), RunProgress::New);
  for (const SweepRun& run : plan.runs) {
    const fs::path run_path = run_dir(run);
    if (!fs::exists(run_path)) continue;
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
      spdlog::warn("sweep: discarding {} (a run of another configuration)", run_path.string());
      fs::remove_all(run_path);
      continue;
    }
    const fs::path case_path = case_dir_of(run_path, run);
    if (fs::exists(case_path / layout::kBest)) {
      const nlohmann::json best = nlohmann::json::parse(
          read_text_file((case_path / layout::kBest).string(), argument, kMaxRunFileBytes), nullptr,
          false);
      if (!best.is_discarded() && best.value("config_hash", std::string()) == run.config_hash) {
        progress_[run.index] = RunProgress::Finished;
        rows_[run.index] = read_run_row(plan, run, run_path);
        continue;
      }
    }
    if (fs::exists(case_path / layout::kCheckpoint))
      progress_[run.index] = RunProgress::Checkpointed;
  }
  for (const auto& entry : fs::directory_iterator(dir_ / layout::kRuns)) {
    const std::string name = entry.path().filename().string();
    const bool planned = std::any_of(plan.runs.begin(), plan.runs.end(),
                                     [&name](const SweepRun& r) { return r.id == name; });
    if (!planned)
      spdlog::warn("sweep: {} is not a run of this sweep (kept, left out of the results)",
                   entry.path().string());
  }
  write_results_files(dir_, plan_, rows_);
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
      } catch (const std::exception& e) {
        const std::lock_guard lock(mutex);
        failures.push_back(fmt::format("{}: {}", run.id, e.what()));
        spdlog::error("sweep: run {} failed: {}", run.id, e.what());
        // An I/O or configuration failure would likely repeat: stop handing out runs.
        halt.store(true);
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t j = 0; j < jobs; ++j) pool.emplace_back(worker);
  }
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!failures.empty()) {
    throw std::runtime_error(fmt::format("{} run(s) failed ({} finished, results written): {}",
                                         failures.size(), outcome.finished,
                                         fmt::join(failures, "; ")));
  }
  const bool all_done = outcome.skipped + outcome.finished == outcome.selected;
  outcome.status = all_done ? 0 : 130;
  if (!options.quiet) {
    const double rate = outcome.wall_time_s > 0
                            ? static_cast<double>(outcome.evaluations) / outcome.wall_time_s
                            : 0;
    if (all_done) {
      spdlog::info(
          "sweep: {} runs finished ({} run now) in {}; {:.1f} evaluations/s; results in {}",
          outcome.selected, outcome.finished, format_duration(outcome.wall_time_s), rate,
          (dir / layout::kResults).string());
    } else {
      spdlog::warn(
          "sweep: stopped with {} of {} runs finished (checkpoints written); rerun the same "
          "command "
          "to continue",
          outcome.skipped + outcome.finished, outcome.selected);
    }
  }
  return outcome;
}

std::size_t merge_sweeps(const fs::path& out, const std::vector<fs::path>& inputs, bool quiet) {
  if (inputs.empty()) throw InputError("DIR", "at least one sweep directory to merge", "none");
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
          "DIR", fmt::format("directories of one sweep (the plan of {})", inputs.front().string()),
          fmt::format("\"{}\" with another plan.csv", input.string()));
    }
    for (const auto& [index, row] : read_results_file(input / layout::kResults)) {
      if (index >= plan.runs.size()) {
        throw InputError((input / layout::kResults).string(), "run indices of the plan",
                         std::to_string(index));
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
  {
    // SweepDirectory checks and locks `out` and writes sweep.toml and plan.csv.
    SweepDirectory target(plan, sweep_text, out, "OUT", false);
    for (const auto& [index, row] : rows) {
      const SweepRun& run = plan.runs[index];
      const fs::path from = source[index] / layout::kRuns / run.id;
      const fs::path to = target.run_dir(run);
      std::error_code ec;
      if (fs::exists(to) && fs::equivalent(from, to, ec)) {
        target.record(row);
        continue;
      }
      const fs::path temporary = to.parent_path() / fmt::format(".{}.tmp-{}", run.id, ::getpid());
      fs::remove_all(temporary);
      fs::copy(from, temporary, fs::copy_options::recursive);
      fs::remove_all(to);
      fs::rename(temporary, to);
      target.record(row);
    }
    write_results_files(out, plan, rows);
  }
  const std::size_t missing = plan.runs.size() - rows.size();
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
  return missing;
}

}  // namespace vssga::app
