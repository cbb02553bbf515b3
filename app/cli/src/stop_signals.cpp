#include "vssga/app/cli/stop_signals.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cstring>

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
  return StopToken(signal_stop);
}

}  // namespace vssga::app
