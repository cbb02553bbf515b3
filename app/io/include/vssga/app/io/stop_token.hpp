#pragma once
/// A request to stop, handed to the long-running drivers (tune, sweep): they poll it between
/// generations and runs, finish the step in hand, checkpoint and return. Who requests a stop
/// (a signal handler, a test, the Python binding) is the caller's business.

#include <atomic>

namespace vssga::app {

/// The flag behind a stop request. Lock-free, so a signal handler may set it.
class StopSource {
 public:
  /// Requests a stop; returns whether one had been requested already.
  bool request() noexcept { return flag_.exchange(true); }
  [[nodiscard]] bool requested() const noexcept { return flag_.load(); }
  void reset() noexcept { flag_.store(false); }

 private:
  std::atomic<bool> flag_{false};
  static_assert(std::atomic<bool>::is_always_lock_free);
};

/// What a driver is given: it can ask, and request (an MPI coordinator passes a stop on to
/// its own loop), but not reset. A default token never stops.
class StopToken {
 public:
  StopToken() noexcept = default;
  explicit StopToken(StopSource& source) noexcept : source_(&source) {}
  [[nodiscard]] bool stop_requested() const noexcept {
    return source_ != nullptr && source_->requested();
  }
  bool request_stop() const noexcept { return source_ != nullptr && source_->request(); }

 private:
  StopSource* source_ = nullptr;
};

}  // namespace vssga::app
