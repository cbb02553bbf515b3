#pragma once
/// SIGINT and SIGTERM as a stop request: the first asks the running driver (tune, sweep) to
/// finish its generation, checkpoint and return 130; a second exits at once with 130. Only
/// the command line installs this; the drivers see nothing but the StopToken they are given.

#include <string>

#include "vssga/app/io/stop_token.hpp"

namespace vssga::app {

/// Installs the handlers and returns the token they set. `after_second` is what the second
/// signal prints before exiting (one line, said as it is: the command to continue with).
[[nodiscard]] StopToken install_stop_signal_handlers(const std::string& after_second);

}  // namespace vssga::app
