#include "vssga/app/plot/plots.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "vssga/core/atomic_file.hpp"

namespace vssga::app {
namespace {

bool is_file_name_char(char c) noexcept {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

/// The gnuplot executable on PATH, or empty. Looked up before fork(): the child may only make
/// async-signal-safe calls, which execv() is and a PATH search (execvp) is not.
std::string find_gnuplot() {
  const char* path = std::getenv("PATH");
  std::string_view dirs = path != nullptr ? path : "/usr/bin:/bin";
  while (true) {
    const std::size_t colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    const std::string candidate = fmt::format("{}/gnuplot", dir.empty() ? "." : dir);
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string_view::npos) return {};
    dirs.remove_prefix(colon + 1);
  }
}

std::chrono::milliseconds time_limit_of(const PlotOptions& options) {
  if (options.time_limit.count() > 0) return options.time_limit;
  if (const char* text = std::getenv("VSSGA_GNUPLOT_TIMEOUT_S"); text != nullptr && *text != 0) {
    char* end = nullptr;
    errno = 0;
    const long seconds = std::strtol(text, &end, 10);
    if (errno == 0 && *end == 0 && seconds >= 1 && seconds <= 3600)
      return std::chrono::seconds(seconds);
    spdlog::warn("VSSGA_GNUPLOT_TIMEOUT_S: expected whole seconds 1..3600, found '{}'; using {} s",
                 gnuplot_text(text), kDefaultPlotTimeLimit.count());
  }
  return kDefaultPlotTimeLimit;
}

/// Closes a file descriptor at the end of a scope.
class Fd {
 public:
  explicit Fd(int fd = -1) noexcept : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const noexcept { return fd_; }
  void reset() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

struct GnuplotRun {
  /// Empty when gnuplot exited with status 0; otherwise why not, as a phrase.
  std::string failure;
  /// gnuplot's stdout and stderr together (its first 4 KiB).
  std::string output;
};

/// Runs gnuplot in `dir` (its working directory) on `script`, within `limit`, killing it (and
/// its process group) on a stop request or at the limit.
///
/// fork/exec rather than popen or system(): no shell ever sees the script or a path. The child
/// gets PR_SET_PDEATHSIG, so should vssga be killed (kill -9) mid-plot, gnuplot dies with it
/// instead of finishing a temporary file after a resume has cleaned the directory; and its own
/// process group, so that a timeout or stop kills whatever it started. Its stdout and stderr go
/// to a pipe read here: gnuplot's messages never reach vssga's stdout (data only) or stderr
/// unasked. SIGPIPE is blocked in this thread while feeding it: a missing or crashing gnuplot
/// gives EPIPE, not the death of vssga. Only async-signal-safe calls between fork and exec (the
/// process has TBB threads). `-d`: no initialisation file (~/.gnuplot) changes the script.
GnuplotRun run_gnuplot(const std::filesystem::path& dir, const std::string& script,
                       std::chrono::milliseconds limit, const StopToken& stop) {
  const std::string gnuplot = find_gnuplot();
  if (gnuplot.empty()) return {"gnuplot is not on PATH (scripts/bootstrap.sh installs it)", {}};
  const Fd dir_fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir_fd.get() < 0)
    return {fmt::format("cannot open its directory ({})", std::strerror(errno)), {}};
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0) return {fmt::format("pipe: {}", std::strerror(errno)), {}};
  Fd in_read(in[0]), in_write(in[1]);
  if (::pipe2(out, O_CLOEXEC) != 0) return {fmt::format("pipe: {}", std::strerror(errno)), {}};
  Fd out_read(out[0]), out_write(out[1]);

  char* const argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>("-d"), nullptr};
  sigset_t pipe_signal, previous;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &previous);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    ::setpgid(0, 0);
    if (::fchdir(dir_fd.get()) != 0) ::_exit(126);
    ::dup2(in_read.get(), STDIN_FILENO);
    ::dup2(out_write.get(), STDOUT_FILENO);
    ::dup2(out_write.get(), STDERR_FILENO);
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    ::execv(gnuplot.c_str(), argv);
    ::_exit(127);
  }
  const int fork_error = errno;
  in_read.reset();
  out_write.reset();
  GnuplotRun run;
  if (child < 0) {
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    return {fmt::format("fork: {}", std::strerror(fork_error)), {}};
  }
  (void)::setpgid(child, child);  // also here: whichever runs first, the group exists on return
  (void)::fcntl(in_write.get(), F_SETFL, O_NONBLOCK);
  (void)::fcntl(out_read.get(), F_SETFL, O_NONBLOCK);

  const auto deadline = std::chrono::steady_clock::now() + limit;
  std::size_t fed = 0;
  if (script.empty()) in_write.reset();
  int status = 0;
  bool reaped = false;
  const auto read_output = [&] {
    char buffer[4096];
    while (out_read.get() >= 0) {
      const ssize_t n = ::read(out_read.get(), buffer, sizeof buffer);
      if (n > 0) {
        run.output.append(
            buffer, std::min<std::size_t>(static_cast<std::size_t>(n),
                                          4096 - std::min<std::size_t>(4096, run.output.size())));
      } else if (n == 0) {
        out_read.reset();  // end of file: gnuplot (and all it started) closed it
      } else if (errno != EINTR) {
        return;  // EAGAIN: nothing more for now
      }
    }
  };
  while (true) {
    if (::waitpid(child, &status, WNOHANG) == child) {
      reaped = true;
      read_output();  // what it wrote before exiting; a descendant holding the pipe is not awaited
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (stop.stop_requested() || now >= deadline) {
      run.failure = stop.stop_requested()
                        ? std::string("a stop was requested, gnuplot was killed")
                        : fmt::format("gnuplot ran past its time limit of {:g} s and was killed",
                                      std::chrono::duration<double>(limit).count());
      break;
    }
    pollfd fds[2];
    nfds_t count = 0;
    if (in_write.get() >= 0) fds[count++] = {in_write.get(), POLLOUT, 0};
    if (out_read.get() >= 0) fds[count++] = {out_read.get(), POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    // A signal interrupts poll (EINTR): a stop is seen at once. Child exit is no poll event;
    // once its output is closed, look for it often.
    const int wait_ms =
        static_cast<int>(std::clamp<long long>(left.count() + 1, 1, out_read.get() >= 0 ? 20 : 2));
    (void)::poll(fds, count, wait_ms);
    if (in_write.get() >= 0) {
      const ssize_t n = ::write(in_write.get(), script.data() + fed, script.size() - fed);
      if (n > 0) fed += static_cast<std::size_t>(n);
      if (fed == script.size() || (n < 0 && errno != EAGAIN && errno != EINTR))
        in_write.reset();  // all fed (end of input), or EPIPE: gnuplot is gone
    }
    read_output();
  }
  if (!reaped) {
    (void)::kill(-child, SIGKILL);
    (void)::kill(child, SIGKILL);
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    run.failure = fmt::format("gnuplot exited with status {}", WEXITSTATUS(status));
  } else if (WIFSIGNALED(status)) {
    run.failure = fmt::format("gnuplot was killed by signal {}", WTERMSIG(status));
  }
  in_write.reset();
  const timespec no_wait{0, 0};
  while (sigtimedwait(&pipe_signal, nullptr, &no_wait) > 0) {
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  return run;
}

/// Empty when `path` is a complete image of `extension` (its end marker present) and on disk
/// (fsync); otherwise why not.
std::string check_complete(const std::filesystem::path& path, std::string_view extension) {
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) return "gnuplot wrote no image";
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) return "gnuplot wrote no image";
  char tail[64] = {};
  const off_t size = st.st_size;
  const std::size_t want = static_cast<std::size_t>(std::min<off_t>(size, sizeof tail));
  if (want == 0 || ::pread(fd.get(), tail, want, size - static_cast<off_t>(want)) !=
                       static_cast<ssize_t>(want)) {
    return "its image is empty or unreadable (is the disk full?)";
  }
  std::string_view end(tail, want);
  bool complete = false;
  if (extension == "png") {
    complete = end.ends_with(std::string_view("IEND\xAE\x42\x60\x82", 8));
  } else {
    while (!end.empty() && (end.back() == '\n' || end.back() == '\r' || end.back() == ' '))
      end.remove_suffix(1);
    complete = end.ends_with("</svg>");
  }
  if (!complete) return "its image is incomplete (is the disk full?)";
  if (::fsync(fd.get()) != 0) return fmt::format("fsync: {}", std::strerror(errno));
  return {};
}

/// The first line of gnuplot's output, printable, for a warning.
std::string first_line(const std::string& output) {
  std::string_view text = output;
  while (!text.empty() && (text.front() == '\n' || text.front() == ' ')) text.remove_prefix(1);
  text = text.substr(0, std::min(text.find('\n'), std::size_t{200}));
  std::string line;
  for (const char c : text) line += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  return line;
}

}  // namespace

std::string gnuplot_file(std::string_view name) {
  if (name.empty() || name == "." || name == ".." ||
      !std::all_of(name.begin(), name.end(), is_file_name_char)) {
    throw std::invalid_argument(
        fmt::format("gnuplot_file: '{}' is not a plain vssga file name", gnuplot_text(name)));
  }
  return fmt::format("'{}'", name);
}

std::string gnuplot_text(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\'')
      out += "''";  // gnuplot doubles a quote inside single quotes
    else if (byte < 0x20 || byte == 0x7f || c == '`')
      out += '?';
    else
      out += c;
  }
  return out + "'";
}

bool render_plot(const std::filesystem::path& dir, const std::string& name,
                 const std::string& plot_commands, const PlotOptions& options) {
  (void)gnuplot_file(name);
  if (options.stop.stop_requested()) return false;
  const std::chrono::milliseconds limit = time_limit_of(options);
  struct Format {
    const char* extension;
    const char* terminal;
  };
  const Format formats[] = {{"png", "pngcairo size 960,640 noenhanced"},
                            {"svg", "svg size 960,640 dynamic noenhanced"}};
  for (const Format& format : formats) {
    const std::string target_name = fmt::format("{}.{}", name, format.extension);
    const std::string temporary_name = core::temporary_name_for(target_name);
    const std::filesystem::path target = dir / target_name;
    const std::filesystem::path temporary = dir / temporary_name;
    const std::string script =
        fmt::format("set terminal {}\nset output {}\n{}\nunset output\n", format.terminal,
                    gnuplot_file(temporary_name), plot_commands);
    const GnuplotRun run = run_gnuplot(dir, script, limit, options.stop);
    std::string problem = run.failure;
    if (problem.empty()) problem = check_complete(temporary, format.extension);
    if (problem.empty()) {
      std::error_code ec;
      std::filesystem::rename(temporary, target, ec);
      if (ec) problem = fmt::format("rename: {}", ec.message());
    }
    if (!problem.empty()) {
      std::error_code ec;
      std::filesystem::remove(temporary, ec);
      const std::string said = first_line(run.output);
      spdlog::warn("plot {} not rendered: {}{}", target.string(), problem,
                   said.empty() ? "" : fmt::format(" (gnuplot: {})", said));
      return false;
    }
    if (!run.output.empty()) spdlog::debug("gnuplot on {}: {}", target.string(), run.output);
  }
  return true;
}

}  // namespace vssga::app
