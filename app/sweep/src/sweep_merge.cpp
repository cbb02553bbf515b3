#include "vssga/app/sweep/sweep_merge.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "named_filesystem_errors.hpp"
#include "vssga/app/io/csv_text.hpp"
#include "vssga/app/io/file_descriptor.hpp"
#include "vssga/app/io/file_kind.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/sweep/sweep_directory.hpp"
#include "vssga/app/sweep/sweep_results.hpp"
#include "vssga/app/sweep/sweep_spec.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

namespace fs = std::filesystem;
using core::InputError;

/// Refuses, by name, anything in a run directory to merge that is not a plain directory or a
/// regular file: a symbolic link (never followed: a link to /etc/passwd would otherwise be
/// copied into OUT as a file), a FIFO (a copy would block), a socket or a device.
void check_mergeable_tree(const fs::path& root) {
  const auto refuse = [](const fs::path& path, const fs::file_status& status) {
    return InputError("DIR",
                      "run directories of directories and regular files only (sweep merge never "
                      "follows symbolic links)",
                      fmt::format("\"{}\" is {}", path.string(), kind_of(status.type())));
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
  // The error is made (errno read) before the descriptors close on the way out.
  const auto fail = [](const fs::path& path, const char* what) {
    return InputError("DIR", "run files that can be copied",
                      fmt::format("\"{}\" ({}: {})", path.string(), what, std::strerror(errno)));
  };
  const FileDescriptor in(::open(from.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (!in.is_open()) throw fail(from, "open");
  struct stat st {};
  if (::fstat(in.get(), &st) != 0 || !S_ISREG(st.st_mode)) {
    throw InputError("DIR", "run directories of directories and regular files only",
                     fmt::format("\"{}\" is not a regular file", from.string()));
  }
  FileDescriptor out(
      ::open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644));
  if (!out.is_open()) throw fail(to, "create");
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const ssize_t n = ::read(in.get(), buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw fail(from, "read");
    if (n == 0) break;
    for (ssize_t done = 0; done < n;) {
      const ssize_t w =
          ::write(out.get(), buffer.data() + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) throw fail(to, "write");
      done += w;
    }
  }
  if (out.close() != 0) throw fail(to, "close");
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
                       fmt::format("\"{}\" is {}", entry.path().string(), kind_of(status.type())));
    }
  }
}

}  // namespace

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
