#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <set>
#include <utility>

#include "vssga/app/cli/command_tune.hpp"
#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/cli/stop_signals.hpp"
#include "vssga/app/io/environment.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

struct VerifyArguments {
  std::string golden = VSSGA_GOLDEN_DIR;
  std::size_t threads = 0;
};

/// Refuses, by name, anything under `root` that is not a directory or a regular file: a golden
/// set is read without following links (a link to /etc/passwd in expected/ used to be compared
/// as if it were a file of the set), and a FIFO or device would block or never end.
void check_golden_tree(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  const auto check = [](const fs::directory_entry& entry) {
    const fs::file_status status = entry.symlink_status();
    const char* kind = fs::is_symlink(status)        ? "a symbolic link"
                       : fs::is_directory(status)    ? nullptr
                       : fs::is_regular_file(status) ? nullptr
                       : fs::is_fifo(status)         ? "a FIFO"
                       : fs::is_socket(status)       ? "a socket"
                                                     : "a device or other special file";
    if (kind != nullptr) {
      throw core::InputError("--golden", "a golden set of directories and regular files (no links)",
                             fmt::format("\"{}\" ({})", entry.path().string(), kind));
    }
  };
  for (const auto& entry : fs::recursive_directory_iterator(root)) check(entry);
}

/// Removes a scratch directory on every way out (a stop, an exception included), so that
/// verify leaves nothing under TMPDIR.
class ScratchDirectory {
 public:
  explicit ScratchDirectory(std::filesystem::path path) : path_(std::move(path)) {}
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Reruns one golden directory (config.toml + expected/) and lists the files that differ;
/// nullopt when `stop` ended the run (nothing compared).
std::optional<std::vector<std::string>> verify_one(const std::filesystem::path& golden,
                                                   const std::filesystem::path& temporary,
                                                   std::size_t threads, const StopToken& stop,
                                                   std::size_t& compared) {
  namespace fs = std::filesystem;
  const fs::path config_path = golden / layout::kConfig;
  const TuneConfig config = parse_tune_config(
      read_text_file(config_path.string(), "--golden", kMaxInputFileBytes), config_path.string());
  const ScratchDirectory scratch_directory(
      temporary / fmt::format("vssga-verify-{}-{}", golden.filename().string(), ::getpid()));
  const fs::path& scratch = scratch_directory.path();
  fs::remove_all(scratch);
  if (std::error_code ec; !fs::create_directories(scratch, ec) || ec) {
    // A TMPDIR that passed the checks but takes no directory (procfs, a full disk).
    throw core::InputError("TMPDIR", "a writable directory for temporary files",
                           fmt::format("\"{}\" ({})", scratch.string(), ec.message()));
  }
  TuneRunOptions options;
  options.threads = threads;
  options.quiet = true;
  options.stop = stop;
  const int status = run_tuning(config, scratch, options);
  if (status == 130 && stop.stop_requested()) return std::nullopt;
  std::vector<std::string> differences;
  if (status != 0) differences.push_back(fmt::format("(run ended with status {})", status));
  // The golden set is every deterministic file the run writes; timing, plots and the
  // Markdown summary are not part of it. An expected file the run did not write, and a
  // written file the golden set lacks, are differences: the check never passes on less.
  const auto is_golden_file = [](const fs::path& name) {
    for (const char* kept : {layout::kConfig, layout::kSummaryCsv, layout::kBest, layout::kHistory,
                             layout::kTransitions}) {
      if (name == kept) return true;
    }
    return false;
  };
  const auto files_under = [&](const fs::path& root, bool golden_only) {
    std::set<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      if (entry.is_directory()) continue;
      if (golden_only && !is_golden_file(entry.path().filename())) continue;
      files.insert(fs::relative(entry.path(), root));
    }
    return files;
  };
  const fs::path expected_dir = golden / "expected";
  const std::set<fs::path> produced = files_under(scratch, true);
  const std::set<fs::path> expected = files_under(expected_dir, false);
  for (const fs::path& relative : expected) {
    ++compared;
    if (!produced.contains(relative)) {
      differences.push_back(
          fmt::format("{} (expected, not written by the run)", relative.string()));
    } else if (!fs::is_regular_file(expected_dir / relative) ||
               read_text_file((scratch / relative).string(), "verify", kMaxRunFileBytes) !=
                   read_text_file((expected_dir / relative).string(), "verify", kMaxRunFileBytes)) {
      differences.push_back(relative.string());
    }
  }
  for (const fs::path& relative : produced) {
    if (!expected.contains(relative)) {
      differences.push_back(fmt::format("{} (written by the run, missing from {})",
                                        relative.string(), expected_dir.string()));
    }
  }
  return differences;
}

/// The golden runs of `args.golden`, each rerun and compared; throws CLI::RuntimeError(1) when
/// one differs.
void run_verify(const VerifyArguments& args) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(args.golden)) {
    throw core::InputError("--golden", "a directory of golden runs",
                           fmt::format("\"{}\"", args.golden));
  }
  if (std::string_view(VSSGA_FLAVOUR_NAME) != "portable") {
    spdlog::warn(
        "golden files hold portable-flavour bits; this {} build may differ in the last bits",
        VSSGA_FLAVOUR_NAME);
  }
  check_golden_tree(args.golden);  // before anything of it is read
  std::vector<fs::path> runs;
  for (const auto& entry : fs::directory_iterator(args.golden)) {
    if (fs::exists(entry.path() / layout::kConfig) && fs::is_directory(entry.path() / "expected")) {
      runs.push_back(entry.path());
    }
  }
  std::sort(runs.begin(), runs.end());
  if (runs.empty()) {
    throw core::InputError("--golden", "directories with config.toml and expected/",
                           fmt::format("none in \"{}\"", args.golden));
  }
  // Checked before the first run: a bad TMPDIR is the environment's fault (exit 2).
  const fs::path temporary = temporary_directory();
  const StopToken stop = install_stop_signal_handlers(
      fmt::format("a scratch directory {}/vssga-verify-*-{} may be left to remove",
                  temporary.string(), ::getpid()));
  bool all_same = true;
  for (const fs::path& run : runs) {
    std::size_t compared = 0;
    const std::optional<std::vector<std::string>> result =
        verify_one(run, temporary, args.threads, stop, compared);
    exit_if_stopped(stop, "verify",
                    fmt::format("golden {} and the ones after it not compared, no scratch run "
                                "left",
                                run.filename().string()));
    const std::vector<std::string>& differences = *result;
    if (differences.empty()) {
      std::cout << fmt::format("golden {}: identical ({} files)\n", run.filename().string(),
                               compared);
    } else {
      all_same = false;
      std::cout << fmt::format("golden {}: DIFFERENT: {}\n", run.filename().string(),
                               fmt::join(differences, ", "));
    }
  }
  if (!all_same) throw CLI::RuntimeError(1);
}

}  // namespace

void register_verify_command(CLI::App& app) {
  auto args = std::make_shared<VerifyArguments>();
  CLI::App* cmd = app.add_subcommand(
      "verify", "Rerun the shipped golden regression runs; exit 1 on any difference");
  cmd->add_option("--golden", args->golden, "directory of golden runs")->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->transform(in_range(kThreadsRange));
  cmd->callback([args] {
    try {
      run_verify(*args);
    } catch (const std::filesystem::filesystem_error& e) {
      // The scratch runs' directory full or gone, a golden file unreadable: the environment,
      // not a bug (exit 2), with the path and the cause.
      throw core::InputError("verify", "a golden set to read and a TMPDIR to write",
                             fmt::format("\"{}\" ({})", e.path1().string(), e.code().message()));
    }
  });
}

}  // namespace vssga::app
