#pragma once
/// The interface between an optimiser and whatever it optimises.

#include <cstddef>
#include <memory>
#include <span>

namespace vssga::core {

/// Per-worker scratch of a problem (buffers, simulator state). A problem derives its own type;
/// `BatchEvaluator` makes one per worker thread up front and hands it back on every call.
struct EvaluationWorkspace {
  virtual ~EvaluationWorkspace() = default;
};

/// The value of one evaluation. Lower cost is better.
struct EvaluationResult {
  /// Finite cost; when `penalized`, the problem's penalty value.
  double cost = 0.0;
  /// True when the problem could not evaluate the point normally (e.g. a diverged simulation)
  /// and returned its penalty instead. An expected outcome, not an error.
  bool penalized = false;

  friend bool operator==(const EvaluationResult&, const EvaluationResult&) = default;
};

/// A cost function of a fixed number of real decision variables.
///
/// Contract for implementers:
/// - `evaluate` is a pure function of `x`: it may use `ws` as scratch, but its result must not
///   depend on what earlier calls left in `ws` (a dirty, reused workspace gives the same result).
/// - `evaluate` must be safe to call concurrently from several threads, each with its own
///   workspace; the problem object itself is shared and read-only.
/// - Expected failures (divergence) are reported as a penalized result with a finite cost;
///   exceptions are for misuse or bugs and abort the batch that contains them.
class EvaluationProblem {
 public:
  virtual ~EvaluationProblem() = default;

  /// Number of decision variables; `evaluate` receives exactly this many values.
  [[nodiscard]] virtual std::size_t dimension() const = 0;

  /// A fresh workspace for one worker. Never null.
  [[nodiscard]] virtual std::unique_ptr<EvaluationWorkspace> make_workspace() const = 0;

  /// Cost of `x` (size `dimension()`), using `ws` (made by this problem's `make_workspace`).
  [[nodiscard]] virtual EvaluationResult evaluate(std::span<const double> x,
                                                  EvaluationWorkspace& ws) const = 0;

  /// How many points `evaluate_batch` takes at once (>= 1, constant for the problem's
  /// lifetime); `BatchEvaluator` hands it chunks of exactly this many. Default 1.
  [[nodiscard]] virtual std::size_t batch_width() const { return 1; }

  /// Evaluates the first `out.size()` points stored row-major in `points` (point i occupies
  /// `points[i * dimension(), (i + 1) * dimension())`), writing result i to `out[i]`.
  /// `points` always holds `batch_width()` points: those past `out.size()` are padding
  /// (copies of a real point, so a SIMD kernel always runs full lanes) whose results nobody
  /// wants. Result i must equal `evaluate(point i, ws)` bit for bit: batching is a speed-up,
  /// never a different function. Same thread-safety as `evaluate`. The default calls
  /// `evaluate` for each real point in turn. Preconditions: points.size() == batch_width() *
  /// dimension(), 1 <= out.size() <= batch_width().
  virtual void evaluate_batch(std::span<const double> points, std::span<EvaluationResult> out,
                              EvaluationWorkspace& ws) const {
    const std::size_t dim = dimension();
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = evaluate(points.subspan(i * dim, dim), ws);
  }
};

}  // namespace vssga::core
