#include "vssga/app/tune/status_line.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <memory>
#include <mutex>

namespace vssga::app {
namespace {

/// The stream the status line is open on (nullptr: none), and the lock every write of the line
/// and of the line-aware logger takes. A mutex is fine here: a few writes per generation, none
/// in the simulation.
std::mutex& line_mutex() {
  static std::mutex m;
  return m;
}
/// Written under the lock; atomic so that status_line_open() may read it without.
std::atomic<std::FILE*> open_stream{nullptr};
static_assert(std::atomic<std::FILE*>::is_always_lock_free);

void end_locked() {
  if (std::FILE* stream = open_stream.load()) {
    std::fputc('\n', stream);
    std::fflush(stream);
    open_stream.store(nullptr);
  }
}

/// spdlog's base_sink formats the message (its own lock); the write itself happens under the
/// status line's lock, after ending the line.
class LineAwareSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit LineAwareSink(std::FILE* stream) : stream_(stream) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t formatted;
    formatter_->format(msg, formatted);
    const std::lock_guard lock(line_mutex());
    end_locked();
    std::fwrite(formatted.data(), 1, formatted.size(), stream_);
    std::fflush(stream_);
  }
  void flush_() override { std::fflush(stream_); }

 private:
  std::FILE* stream_;
};

/// Carriage return, erase to the end of the line, the text; with `end_line` a line end too
/// (the line is then closed, else open on `stream`). A line open on another stream is ended.
void draw(std::FILE* stream, std::string_view text, bool end_line) {
  const std::lock_guard lock(line_mutex());
  if (open_stream.load() != stream) end_locked();
  fmt::print(stream, "\r\x1b[K{}{}", text, end_line ? "\n" : "");
  std::fflush(stream);
  open_stream.store(end_line ? nullptr : stream);
}

}  // namespace

void show_status_line(std::FILE* stream, std::string_view text) {
  draw(stream, text, false);
}

void finish_status_line(std::FILE* stream, std::string_view text) {
  draw(stream, text, true);
}

bool status_line_open() noexcept {
  return open_stream.load() != nullptr;
}

void end_status_line() {
  const std::lock_guard lock(line_mutex());
  end_locked();
}

void install_line_aware_logger(const std::string& name, std::FILE* stream) {
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>(name, std::make_shared<LineAwareSink>(stream)));
}

}  // namespace vssga::app
