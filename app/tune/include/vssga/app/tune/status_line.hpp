#pragma once
/// The one status line a terminal holds open while `vssga tune` runs (ProgressDisplay's live
/// line), and the log that respects it. The line has no line end while it is open, so anything
/// else written to the terminal would run into it: a warning, or the error a worker thread logs
/// for a failed evaluation in the middle of a generation. Every write of the status line and
/// every line of the line-aware logger goes through one lock, and the logger first ends an open
/// status line, so a log line from any thread starts on a line of its own; the next update
/// draws the status line again below it.

#include <cstdio>
#include <string>
#include <string_view>

namespace vssga::app {

/// Draws `text` as the status line on `stream`: carriage return, erase to the end of the line,
/// the text, no line end; flushed. The line is then open.
void show_status_line(std::FILE* stream, std::string_view text);

/// Replaces the status line on `stream` with `text` and ends the line; the line is then closed.
void finish_status_line(std::FILE* stream, std::string_view text);

/// Ends an open status line (one line end on its stream), so that what is written next starts
/// on a line of its own. Does nothing when no line is open.
void end_status_line();

/// Whether a status line is open now, read without the lock: for a signal handler, which may
/// not take one (the line's stream is a lock-free atomic, written under the lock).
[[nodiscard]] bool status_line_open() noexcept;

/// Makes spdlog's default logger one named `name` that writes each message as a line to
/// `stream` (the tool's is stderr), with spdlog's default pattern, after ending an open status
/// line. Safe from any thread.
void install_line_aware_logger(const std::string& name, std::FILE* stream);

}  // namespace vssga::app
