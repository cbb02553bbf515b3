#pragma once
/// SIGINT, SIGTERM and SIGHUP as a stop request: the first asks the running command (tune,
/// sweep, verify, report, simulate) to give up the step in hand, checkpoint where it can,
/// remove its temporary files and return 130; a second exits at once with 130. SIGHUP (an SSH
/// session that drops) stops like SIGTERM, so that a run keeps its checkpoint; it is left
/// alone when it was ignored at start (nohup: the run goes on). Only the command line
/// installs this; the drivers see nothing but the StopToken they are given.

#include <string>
#include <string_view>

#include "vssga/app/io/stop_token.hpp"

namespace vssga::app {

/// Installs the handlers and returns the token they set. `after_second` is what the second
/// signal prints before exiting (one line, said as it is: the command to continue with).
[[nodiscard]] StopToken install_stop_signal_handlers(const std::string& after_second);

/// When `stop` was requested: says so on stderr ("vssga <command>: stopped by a signal; <what
/// now>") and throws CLI::RuntimeError(130), the command's exit status. For a command that
/// polls its token itself (verify, report, simulate).
void exit_if_stopped(const StopToken& stop, std::string_view command, std::string_view what_now);

}  // namespace vssga::app
