#include "vssga/core/batch_evaluator.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "vssga/core/error.hpp"

// ThreadSanitizer sees only instrumented code, and Debian's libtbb is not instrumented: the
// hand-offs inside the library (task spawn, steal, join) are invisible to it. What oneTBB
// guarantees at the boundary of a parallel algorithm is made visible here instead:
// everything the caller did before arena.execute() happens before each task body, and each
// task body happens before execute() returns; consecutive uses of one arena slot's workspace
// are ordered; the body object is ordered from its construction to its use (ItemRangeBody).
// Tasks do not otherwise synchronise with one another, so a race between two of our items
// (state shared behind the problem's back, say) is still reported: the tsan canary test proves
// it. See docs/RELIABILITY.md; other builds compile these to nothing.
#if defined(__SANITIZE_THREAD__)
#define VSSGA_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VSSGA_TSAN 1
#endif
#endif
#ifdef VSSGA_TSAN
#include <sanitizer/tsan_interface.h>
// The address only names a synchronisation object: nothing is written through it.
#define VSSGA_HAPPENS_BEFORE(address) \
  __tsan_release(const_cast<void*>(static_cast<const void*>(address)))
#define VSSGA_HAPPENS_AFTER(address) \
  __tsan_acquire(const_cast<void*>(static_cast<const void*>(address)))
#else
#define VSSGA_HAPPENS_BEFORE(address) ((void)(address))
#define VSSGA_HAPPENS_AFTER(address) ((void)(address))
#endif

namespace vssga::core {
namespace {

constexpr std::size_t kMaxThreads = 4096;
constexpr std::size_t kMaxBatchWidth = 1024;
constexpr std::size_t kNoFailure = std::numeric_limits<std::size_t>::max();

std::string describe_failure(std::size_t index, const std::vector<double>& point,
                             const std::string& cause) {
  return fmt::format("evaluation of item {} (x = [{}]) failed: {}", index, fmt::join(point, ", "),
                     cause);
}

/// The first failure of a batch, by lowest index. Touched only on the failure path, so the
/// mutex costs nothing in a healthy batch.
class FailureRecord {
 public:
  void record(std::size_t index, std::string message) {
    const std::lock_guard lock(mutex_);
    if (index < index_) {
      index_ = index;
      message_ = std::move(message);
    }
  }
  [[nodiscard]] bool failed() const { return index_ != kNoFailure; }
  [[nodiscard]] std::size_t index() const { return index_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::mutex mutex_;
  std::size_t index_ = kNoFailure;
  std::string message_;
};

/// The body of the batch's parallel_for: calls `item(i)` for each index of its range until
/// `stop` is set. A class rather than a lambda for ThreadSanitizer only: oneTBB copies the body
/// into a task object on the thread that splits the range, runs it on whichever thread takes
/// the task, and later reuses the task's memory, each hand-off inside the uninstrumented
/// library. The constructors and operator() mark exactly those hand-offs on the object's own
/// address (no-ops in other builds).
template <typename Item>
class ItemRangeBody {
 public:
  ItemRangeBody(const Item& item, const std::atomic<bool>& stop, const char& dispatched,
                const char& completed)
      : item_(&item), stop_(&stop), dispatched_(&dispatched), completed_(&completed) {
    VSSGA_HAPPENS_BEFORE(this);
  }
  ItemRangeBody(const ItemRangeBody& other) {
    VSSGA_HAPPENS_AFTER(this);    // the memory's last user (a finished task) is done with it
    VSSGA_HAPPENS_AFTER(&other);  // `other` as the thread that made it left it
    item_ = other.item_;
    stop_ = other.stop_;
    dispatched_ = other.dispatched_;
    completed_ = other.completed_;
    VSSGA_HAPPENS_BEFORE(this);
  }
  ItemRangeBody& operator=(const ItemRangeBody&) = delete;
  ~ItemRangeBody() = default;

  void operator()(const tbb::blocked_range<std::size_t>& range) const {
    VSSGA_HAPPENS_AFTER(this);
    VSSGA_HAPPENS_AFTER(dispatched_);
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (stop_->load(std::memory_order_relaxed)) break;
      // Isolation: should the problem itself use TBB, a thread waiting inside it must not pick
      // up another of our items, which would reuse this slot's workspace re-entrantly.
      tbb::this_task_arena::isolate([this, i] { (*item_)(i); });
    }
    VSSGA_HAPPENS_BEFORE(completed_);
    VSSGA_HAPPENS_BEFORE(this);  // last: the task's memory may be reused once this returns
  }

 private:
  const Item* item_;
  const std::atomic<bool>* stop_;
  const char* dispatched_;
  const char* completed_;
};

}  // namespace

BatchEvaluationError::BatchEvaluationError(std::size_t index, std::vector<double> point,
                                           std::string cause)
    : std::runtime_error(describe_failure(index, point, cause)),
      index_(index),
      point_(std::move(point)),
      cause_(std::move(cause)) {}

std::size_t default_thread_count() {
  // tbb::info::default_concurrency honours the affinity mask (taskset, cgroups), unlike
  // std::thread::hardware_concurrency, so a restricted process does not oversubscribe.
  return static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency()));
}

struct BatchEvaluator::Impl {
  Impl(const EvaluationProblem& p, std::size_t n)
      : problem(&p),
        dimension(p.dimension()),
        threads(n),
        // Raise TBB's process-wide worker limit when more threads than cores are asked for
        // (e.g. a 4-thread determinism check on 2 cores); it never lowers the default.
        parallelism(tbb::global_control::max_allowed_parallelism,
                    std::max<std::size_t>(n, default_thread_count())),
        arena(static_cast<int>(n)) {}

  const EvaluationProblem* problem;
  std::size_t dimension;
  std::size_t threads;
  std::size_t width = 1;  ///< the problem's batch_width()
  /// Per arena slot: the padded last chunk's points (width of them), sized up front.
  std::vector<std::vector<double>> padded_points;
  tbb::global_control parallelism;
  tbb::task_arena arena;
  /// workspaces[s] belongs to arena slot s; a slot runs one task at a time (see isolate below).
  std::vector<std::unique_ptr<EvaluationWorkspace>> workspaces;
  std::atomic<bool> busy{false};
  /// A stop request from outside (stop_when), polled before each chunk; may be null.
  const std::atomic<bool>* stop_request = nullptr;
  /// Addresses that only name the two happens-before edges above for ThreadSanitizer.
  char dispatched = 0;
  char completed = 0;
};

BatchEvaluator::BatchEvaluator(const EvaluationProblem& problem, std::size_t threads) {
  if (threads < 1 || threads > kMaxThreads) {
    throw InputError("threads", fmt::format("1 to {}", kMaxThreads), fmt::format("{}", threads));
  }
  impl_ = std::make_unique<Impl>(problem, threads);
  const std::size_t width = problem.batch_width();
  if (width < 1 || width > kMaxBatchWidth) {
    throw std::invalid_argument(fmt::format(
        "BatchEvaluator: batch_width() returned {}, expected 1 to {}", width, kMaxBatchWidth));
  }
  impl_->width = width;
  if (width > 1) {
    impl_->padded_points.assign(threads, std::vector<double>(width * impl_->dimension));
  }
  impl_->workspaces.reserve(threads);
  for (std::size_t s = 0; s < threads; ++s) {
    auto ws = problem.make_workspace();
    if (!ws) throw std::invalid_argument("BatchEvaluator: make_workspace() returned null");
    impl_->workspaces.push_back(std::move(ws));
  }
  impl_->arena.initialize();  // fail here, not in the first batch, if threads are unavailable
}

BatchEvaluator::~BatchEvaluator() = default;
BatchEvaluator::BatchEvaluator(BatchEvaluator&&) noexcept = default;
BatchEvaluator& BatchEvaluator::operator=(BatchEvaluator&&) noexcept = default;

void BatchEvaluator::stop_when(const std::atomic<bool>* flag) noexcept {
  impl_->stop_request = flag;
}

std::size_t BatchEvaluator::thread_count() const noexcept {
  return impl_->threads;
}
std::size_t BatchEvaluator::dimension() const noexcept {
  return impl_->dimension;
}
const EvaluationProblem& BatchEvaluator::problem() const noexcept {
  return *impl_->problem;
}

void BatchEvaluator::evaluate(std::span<const double> points, std::span<EvaluationResult> out) {
  Impl& impl = *impl_;
  const std::size_t count = out.size();
  const std::size_t dim = impl.dimension;
  if (points.size() != count * dim) {
    throw std::invalid_argument(fmt::format(
        "BatchEvaluator::evaluate: expected {} values ({} points of dimension {}), found {}",
        count * dim, count, dim, points.size()));
  }
  if (count == 0) return;

  bool expected = false;
  if (!impl.busy.compare_exchange_strong(expected, true)) {
    throw std::logic_error("BatchEvaluator::evaluate called concurrently on one evaluator");
  }
  struct BusyRelease {
    std::atomic<bool>& flag;
    ~BusyRelease() { flag.store(false); }
  } release{impl.busy};

  std::atomic<bool> stop{false};
  FailureRecord failure;
  // Set when a chunk was skipped for a stop request: the batch is then incomplete.
  std::atomic<bool> skipped{false};
  const std::atomic<bool>* const stop_request = impl.stop_request;
  if (stop_request != nullptr && stop_request->load(std::memory_order_relaxed))
    throw BatchStopped();

  const std::size_t width = impl.width;
  const std::size_t chunks = (count + width - 1) / width;

  // Chunk c holds items [c * width, min((c + 1) * width, count)); with width 1 a chunk is one
  // item and this is the per-item path.
  const auto evaluate_chunk = [&](std::size_t c) {
    // A stop request skips the chunks not yet begun; the ones in hand finish (a simulation
    // cannot be cut short), so a stop waits for at most one chunk per thread.
    if (stop_request != nullptr && stop_request->load(std::memory_order_relaxed)) {
      skipped.store(true, std::memory_order_relaxed);
      stop.store(true, std::memory_order_relaxed);
      return;
    }
    const std::size_t first = c * width;
    const std::size_t n = std::min(width, count - first);
    // Catch everything here: an exception must never escape into TBB's scheduler half-way, and
    // the caller wants the item index, which only this frame knows.
    std::size_t current = first;  // the item blamed for an exception
    try {
      const int slot_index = tbb::this_task_arena::current_thread_index();
      if (slot_index < 0 || static_cast<std::size_t>(slot_index) >= impl.threads) {
        throw std::logic_error(fmt::format("arena slot {} out of range", slot_index));
      }
      const auto slot = static_cast<std::size_t>(slot_index);
      EvaluationWorkspace& workspace = *impl.workspaces[slot];
      // A slot is held by one thread at a time, but may pass to another thread between two
      // items (through the library): consecutive uses of one workspace are ordered.
      VSSGA_HAPPENS_AFTER(&workspace);
      struct SlotRelease {  // on the way out, exceptions included
        void* address;
        ~SlotRelease() { VSSGA_HAPPENS_BEFORE(address); }
      } const slot_release{&workspace};
      const auto check_finite = [&](std::size_t item, const EvaluationResult& result) {
        if (!std::isfinite(result.cost)) {
          current = item;
          throw std::runtime_error(
              fmt::format("the problem returned a non-finite cost ({})", result.cost));
        }
      };
      if (width == 1) {
        const EvaluationResult result =
            impl.problem->evaluate(points.subspan(first * dim, dim), workspace);
        check_finite(first, result);
        out[first] = result;
        return;
      }
      std::span<const double> chunk_points = points.subspan(first * dim, n * dim);
      const std::span<EvaluationResult> chunk_out = out.subspan(first, n);
      if (n < width) {
        // The last chunk, padded with copies of its last point; the problem is asked for the
        // n real results only.
        std::vector<double>& padded = impl.padded_points[slot];
        std::copy(chunk_points.begin(), chunk_points.end(), padded.begin());
        for (std::size_t k = n; k < width; ++k) {
          std::copy(chunk_points.end() - static_cast<std::ptrdiff_t>(dim), chunk_points.end(),
                    padded.begin() + static_cast<std::ptrdiff_t>(k * dim));
        }
        chunk_points = padded;
      }
      try {
        impl.problem->evaluate_batch(chunk_points, chunk_out, workspace);
      } catch (...) {
        // Which item failed: each again on its own, in order, so the error names the first.
        for (std::size_t k = 0; k < n; ++k) {
          current = first + k;
          (void)impl.problem->evaluate(points.subspan((first + k) * dim, dim), workspace);
        }
        current = first;
        throw;  // only the batch call failed: blame the chunk's first item
      }
      for (std::size_t k = 0; k < n; ++k) check_finite(first + k, chunk_out[k]);
    } catch (const std::exception& e) {
      failure.record(current, e.what());
      stop.store(true, std::memory_order_relaxed);
    } catch (...) {
      failure.record(current, "unknown exception");
      stop.store(true, std::memory_order_relaxed);
    }
  };

  const ItemRangeBody body(evaluate_chunk, stop, impl.dispatched, impl.completed);
  VSSGA_HAPPENS_BEFORE(&impl.dispatched);
  // The calling thread always joins the arena (one evaluate at a time, a slot reserved for
  // it), so this functor runs here and only the parallel_for's tasks cross threads.
  try {
    impl.arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), body,
                        tbb::simple_partitioner{});  // grain 1: a chunk can be costly (simulations)
    });
  } catch (const std::runtime_error& e) {
    // oneTBB starts its worker threads with the first parallel work, and reports a thread that
    // cannot start (a memory or process limit: ulimit -v, -u) as a runtime_error "pthread_create
    // has failed: <strerror>". That is the environment, not a bug: name the resource.
    if (std::string_view(e.what()).find("pthread_create") == std::string_view::npos) throw;
    throw InputError(
        "threads",
        fmt::format("memory and processes to start {} evaluator threads (ulimit -v, -u?)",
                    impl.threads),
        e.what());
  }
  VSSGA_HAPPENS_AFTER(&impl.completed);

  if (failure.failed()) {
    const std::size_t i = failure.index();
    const auto point = points.subspan(i * dim, dim);
    throw BatchEvaluationError(i, std::vector<double>(point.begin(), point.end()),
                               failure.message());
  }
  if (skipped.load(std::memory_order_relaxed)) throw BatchStopped();
}

}  // namespace vssga::core
