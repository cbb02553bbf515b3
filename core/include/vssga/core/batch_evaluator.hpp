#pragma once
/// Parallel evaluation of a batch of points on a fixed-size oneTBB arena.

#include <atomic>
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "vssga/core/evaluation_problem.hpp"

namespace vssga::core {

/// One item of a batch threw (or returned a non-finite cost).
/// `what()` reads "evaluation of item <index> (x = [<values>]) failed: <cause>".
class BatchEvaluationError : public std::runtime_error {
 public:
  BatchEvaluationError(std::size_t index, std::vector<double> point, std::string cause);

  /// Index of the failing item in the batch (the lowest one seen when several failed).
  [[nodiscard]] std::size_t index() const noexcept { return index_; }
  /// The decision variables of the failing item.
  [[nodiscard]] const std::vector<double>& point() const noexcept { return point_; }
  /// The original exception's message.
  [[nodiscard]] const std::string& cause() const noexcept { return cause_; }

 private:
  std::size_t index_;
  std::vector<double> point_;
  std::string cause_;
};

/// A batch given up because a stop was requested (BatchEvaluator::stop_when) before all of its
/// items were evaluated. Its results are incomplete and must not be used: the caller treats
/// the batch as never evaluated.
class BatchStopped : public std::runtime_error {
 public:
  BatchStopped() : std::runtime_error("batch evaluation stopped on request") {}
};

/// Threads available to this process (honours the CPU affinity mask); at least 1.
[[nodiscard]] std::size_t default_thread_count();

/// Evaluates batches of points of one problem on a private task arena of exactly `threads`
/// threads (the calling thread included), with one workspace per arena slot made up front.
///
/// Chunks: items go to the problem `problem.batch_width()` at a time (its `evaluate_batch`;
/// width 1: `evaluate`), the last chunk padded with copies of its last point (their results
/// dropped); a chunk is the unit of work of a thread.
///
/// Determinism: item i's result is written to `out[i]` and depends only on point i, so the
/// output is bit-identical for every thread count and chunking. No locks and no allocation
/// per item (padding buffers are made up front, one per thread).
///
/// Thread-safety: one `evaluate` call at a time per evaluator (the workspaces are its state);
/// a concurrent second call throws `std::logic_error` instead of sharing them.
/// Note: oneTBB caps the worker pool process-wide (by default at the hardware concurrency), so
/// asking for more threads than cores is allowed but gives no more parallelism.
class BatchEvaluator {
 public:
  /// Keeps a reference to `problem` (which must outlive the evaluator) and calls its
  /// `make_workspace()` `threads` times.
  /// Throws InputError ("threads") unless 1 <= threads <= 4096, std::invalid_argument when
  /// the problem hands out a null workspace or a batch width outside 1..1024.
  BatchEvaluator(const EvaluationProblem& problem, std::size_t threads);
  ~BatchEvaluator();
  BatchEvaluator(BatchEvaluator&&) noexcept;
  BatchEvaluator& operator=(BatchEvaluator&&) noexcept;
  BatchEvaluator(const BatchEvaluator&) = delete;
  BatchEvaluator& operator=(const BatchEvaluator&) = delete;

  /// Evaluates `out.size()` points stored row-major in `points` (point i occupies
  /// `points[i * dimension, (i + 1) * dimension)`), writing result i to `out[i]`.
  ///
  /// Throws std::invalid_argument when `points.size() != out.size() * dimension()`.
  /// With a stop flag (stop_when) that is set while the batch runs, the chunks not yet begun
  /// are skipped and the call throws BatchStopped (`out` unspecified): a stop costs at most
  /// the chunk each thread has in hand. A batch that every chunk finished is returned as
  /// usual, whenever the flag was set, so a complete batch's results never depend on it.
  /// When an item throws or returns a non-finite cost, the remaining items are skipped and
  /// the call throws `BatchEvaluationError` for the lowest failing index seen (a chunk whose
  /// batch call throws is evaluated again item by item to find it); `out` is then
  /// unspecified. The evaluator stays usable afterwards.
  void evaluate(std::span<const double> points, std::span<EvaluationResult> out);

  /// From now on, every evaluate() polls `*flag` before each chunk (nullptr: never stops).
  /// The flag must outlive the evaluator or a later stop_when(nullptr); it may be set from
  /// any thread or a signal handler (a lock-free atomic).
  void stop_when(const std::atomic<bool>* flag) noexcept;

  [[nodiscard]] std::size_t thread_count() const noexcept;
  [[nodiscard]] std::size_t dimension() const noexcept;
  [[nodiscard]] const EvaluationProblem& problem() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vssga::core
