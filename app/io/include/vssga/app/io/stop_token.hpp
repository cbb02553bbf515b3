#pragma once
/// A request to stop, handed to the long-running drivers (tune, sweep, verify, report): they
/// poll it between generations and runs, and their batch evaluator between simulations; they
/// give up the generation in hand (its results unused), checkpoint and return. Who requests a stop
/// (a signal handler, a test, the Python binding) is the caller's business.

#include <atomic>
#include <stdexcept>

namespace vssga::app {

/// The flag behind a stop request. Lock-free, so a signal handler may set it.
class StopSource {
 public:
  /// Requests a stop; returns whether one had been requested already.
  bool request() noexcept { return flag_.exchange(true); }
  [[nodiscard]] bool requested() const noexcept { return flag_.load(); }
  void reset() noexcept { flag_.store(false); }
  /// The flag itself, for a poller below the app (core::BatchEvaluator::stop_when).
  [[nodiscard]] const std::atomic<bool>& flag() const noexcept { return flag_; }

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
  /// The flag behind the token (nullptr for a default token), for core::BatchEvaluator's
  /// stop_when: a batch then stops within one simulation per thread.
  [[nodiscard]] const std::atomic<bool>* flag() const noexcept {
    return source_ != nullptr ? &source_->flag() : nullptr;
  }

 private:
  StopSource* source_ = nullptr;
};

/// Thrown by a driver that returns a result rather than a status (the report) when it gives
/// up on a stop request, before it writes its result.
class StopRequested : public std::runtime_error {
 public:
  StopRequested() : std::runtime_error("stopped on request") {}
};

}  // namespace vssga::app
