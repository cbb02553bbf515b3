#pragma once
/// Runs the built `vssga` binary as a user would: arguments, exit status, stdout, stderr, with
/// a deadline (a hang is a failure, not a stuck test), optional file-size and memory limits and
/// environment, and asynchronous start for signal and kill tests.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vssga::test {

/// How a child process ended.
struct RunResult {
  int status = -1;         ///< exit status, or -1 when killed by a signal
  int signal = 0;          ///< the signal that killed it, 0 when it exited
  bool timed_out = false;  ///< still running at the deadline (then killed with SIGKILL)
  std::string out, err;    ///< everything it wrote to stdout and stderr
  double seconds = 0;      ///< wall time
  long max_rss_kib = 0;    ///< peak resident set size (getrusage of the child)

  /// "exit 2", "signal 9", "timed out": for failure messages.
  [[nodiscard]] std::string describe() const;
};

struct RunOptions {
  std::chrono::milliseconds timeout{120'000};
  /// ulimit -f for the child, in 512-byte blocks (the shell's unit).
  std::optional<long> file_size_limit_blocks;
  /// ulimit -v for the child (its address space), in KiB.
  std::optional<long> memory_limit_kib;
  /// "NAME=value" entries added to (or replacing in) the inherited environment.
  std::vector<std::string> environment;
  /// The child's working directory (default: the test's).
  std::optional<std::filesystem::path> working_directory;
};

/// A running vssga. The destructor kills it (SIGKILL) if it is still running.
class Process {
 public:
  Process(const std::vector<std::string>& args, const RunOptions& options = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  /// True while the child has not exited (reaps it when it has).
  [[nodiscard]] bool running();
  void send(int signal) const;
  /// Waits for the end (up to the options' timeout from the start) and collects the output.
  RunResult wait();

 private:
  bool poll(bool block_until_deadline);

  pid_t pid_ = -1;
  RunOptions options_;
  std::filesystem::path out_path_, err_path_;
  std::chrono::steady_clock::time_point start_;
  bool reaped_ = false;
  RunResult result_;
};

/// Runs vssga to completion.
RunResult run_vssga(const std::vector<std::string>& args, const RunOptions& options = {});

/// The path of the vssga binary under test.
[[nodiscard]] std::string vssga_binary();

/// True when the child's stderr holds a sanitizer report (ASan, UBSan, LSan, TSan).
[[nodiscard]] bool has_sanitizer_report(const std::string& err);

/// A fresh directory under the temp dir, removed (recursively, made writable first) at the end.
class TempTree {
 public:
  explicit TempTree(const std::string& name);
  ~TempTree();
  TempTree(const TempTree&) = delete;
  TempTree& operator=(const TempTree&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  /// Writes `content` to path()/relative (creating directories) and returns the full path.
  std::filesystem::path write(const std::string& relative, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

[[nodiscard]] std::string read_file(const std::filesystem::path& path);

/// Every regular file under `dir` (relative paths, sorted).
[[nodiscard]] std::vector<std::string> files_in(const std::filesystem::path& dir);

/// Checks that every file a run leaves behind is complete: *.json, *.toml, *.csv, *.md,
/// *.vck, *.png, *.svg parse (or carry their end markers); empty ".vssga.lock" and ".sweep.lock"
/// files and temporary ".*.vssga-tmp-*" leftovers are allowed. Returns one line per bad file
/// (empty: all good). A checkpoint is read with the hash of its run's config.toml, the one beside
/// its case directory (written before any checkpoint); works for a tune and a sweep directory.
[[nodiscard]] std::vector<std::string> incomplete_files(const std::filesystem::path& dir);

/// A small tuning configuration (TOML): one case, a short trajectory, a few generations.
[[nodiscard]] std::string tiny_tune_config(int population = 12, int generations = 8, int seed = 3);

/// A configuration whose every simulation takes a while (about 0.3 s: 10^5 servo steps of RK4
/// with 4 substeps), for the stop tests: with --lanes 1 a thread holds one simulation at a
/// time, so a stop lands in the middle of a generation.
[[nodiscard]] std::string slow_tune_config(int population, int generations);

}  // namespace vssga::test
