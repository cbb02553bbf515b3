#include "vssga/app/plot/plots.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <system_error>

namespace vssga::app {

std::string gnuplot_quote(const std::filesystem::path& path) {
  std::string out = "'";
  for (const char c : path.string()) {
    if (c == '\'')
      out += "''";  // gnuplot doubles a quote inside single quotes
    else
      out += c;
  }
  return out + "'";
}

namespace {

/// Feeds `script` to a gnuplot child; true when it exits with status 0.
///
/// fork/exec rather than popen, for two reasons. The child gets PR_SET_PDEATHSIG: should vssga
/// be killed (kill -9) mid-plot, gnuplot dies with it instead of finishing a temporary file in
/// the run directory after a resume has cleaned it. And SIGPIPE is blocked in this thread
/// while writing: a missing or crashing gnuplot gives EPIPE, not the death of vssga.
/// Only async-signal-safe calls between fork and exec (the process has TBB threads).
/// Returns false, without forking, when gnuplot is not on PATH.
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

bool run_gnuplot(const std::string& script) {
  const std::string gnuplot = find_gnuplot();
  if (gnuplot.empty()) return false;
  char* const argv[] = {const_cast<char*>("gnuplot"), nullptr};
  sigset_t pipe_signal, previous;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &previous);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    return false;
  }
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    ::dup2(fds[0], STDIN_FILENO);
    ::dup2(STDOUT_FILENO, STDERR_FILENO);  // as "gnuplot 2>&1": its complaints on our stdout
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    ::execv(gnuplot.c_str(), argv);
    ::_exit(127);
  }
  ::close(fds[0]);
  bool ok = child > 0;
  const char* data = script.data();
  std::size_t left = script.size();
  while (ok && left > 0) {
    const ssize_t written = ::write(fds[1], data, left);
    if (written < 0 && errno == EINTR) continue;
    ok = written > 0;
    if (ok) {
      data += written;
      left -= static_cast<std::size_t>(written);
    }
  }
  ::close(fds[1]);
  if (child > 0) {
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  const timespec no_wait{0, 0};
  while (sigtimedwait(&pipe_signal, nullptr, &no_wait) > 0) {
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  return ok;
}

}  // namespace

bool render_plot(const std::filesystem::path& dir, const std::string& name,
                 const std::string& plot_commands) {
  struct Format {
    const char* extension;
    const char* terminal;
  };
  const Format formats[] = {{"png", "pngcairo size 960,640 noenhanced"},
                            {"svg", "svg size 960,640 dynamic noenhanced"}};
  for (const Format& format : formats) {
    const std::filesystem::path target = dir / fmt::format("{}.{}", name, format.extension);
    const std::filesystem::path temporary =
        dir / fmt::format(".{}.{}.tmp-{}", name, format.extension, ::getpid());
    const std::string script =
        fmt::format("set terminal {}\nset output {}\n{}\nunset output\n", format.terminal,
                    gnuplot_quote(temporary), plot_commands);
    bool ok = run_gnuplot(script);
    std::error_code ec;
    if (ok && std::filesystem::exists(temporary, ec)) {
      std::filesystem::rename(temporary, target, ec);
      ok = !ec;
    } else {
      ok = false;
    }
    if (!ok) {
      std::filesystem::remove(temporary, ec);
      spdlog::warn("plot {} not rendered (is gnuplot installed? scripts/bootstrap.sh installs it)",
                   target.string());
      return false;
    }
  }
  return true;
}

}  // namespace vssga::app
