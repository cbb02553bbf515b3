#include "vssga/app/cli/stop_signals.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <csignal>
#include <cstring>
#include <iostream>

#include "vssga/app/tune/status_line.hpp"

namespace vssga::app {
namespace {

StopSource signal_stop;
/// The second signal's message, composed before the handlers are installed: a handler may
/// only make async-signal-safe calls, so it writes these bytes as they are.
std::array<char, 1024> second_message{};
std::size_t second_message_size = 0;

void on_signal(int) {
  if (signal_stop.request()) {
    // tune's live status line has no line end while it is open: start the message below it.
    if (status_line_open()) (void)!::write(STDERR_FILENO, "\n", 1);
    (void)!::write(STDERR_FILENO, second_message.data(), second_message_size);
    ::_exit(130);
  }
}

}  // namespace

StopToken install_stop_signal_handlers(const std::string& after_second) {
  const std::string line = "vssga: second interrupt: exiting now; " + after_second + "\n";
  second_message_size = std::min(line.size(), second_message.size());
  std::memcpy(second_message.data(), line.data(), second_message_size);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Before, a dropped SSH session killed tune and sweep (exit 129) between checkpoints. Under
  // nohup (SIGHUP ignored from the start) the user asked for the run to go on: it does.
  if (std::signal(SIGHUP, on_signal) == SIG_IGN) std::signal(SIGHUP, SIG_IGN);
  return StopToken(signal_stop);
}

void exit_if_stopped(const StopToken& stop, std::string_view command, std::string_view what_now) {
  if (!stop.stop_requested()) return;
  std::cerr << fmt::format("vssga {}: stopped by a signal; {}\n", command, what_now);
  throw CLI::RuntimeError(130);
}

}  // namespace vssga::app
