#pragma once
/// Fault containment for long runs: one evaluation that throws or returns a non-finite cost
/// must not end an hours-long optimisation, nor poison its statistics with a NaN.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "vssga/core/evaluation_problem.hpp"

namespace vssga::core {

/// What went wrong in one contained evaluation.
struct EvaluationFailure {
  std::vector<double> x;  ///< the decision variables of the failing evaluation
  std::string cause;      ///< the exception's message, or "non-finite cost (nan)"
};

/// Wraps a problem so that an evaluation which throws a std::exception (std::bad_alloc
/// excepted) or returns a non-finite cost becomes `{penalty, penalized = true}`: an ordinary
/// result, counted by `failures()`.
///
/// The first failure is handed to `on_first_failure` (once per ContainedProblem, from the
/// evaluating thread; the callback must be thread-safe with respect to the caller, e.g. a
/// logger). std::bad_alloc is rethrown: running out of memory is not a property of the point,
/// and penalising it would make the result depend on the machine. Anything that is not a
/// std::exception is rethrown too.
///
/// Determinism: a failing point gets the same penalty whichever thread evaluates it, so a run
/// stays bit-identical as long as the failure itself is deterministic.
/// Thread-safety: as the wrapped problem; the counter is atomic.
class ContainedProblem final : public EvaluationProblem {
 public:
  using FailureHandler = std::function<void(const EvaluationFailure&)>;

  /// Keeps a reference to `inner`, which must outlive this object. Throws InputError
  /// ("penalty") unless `penalty` is finite.
  ContainedProblem(const EvaluationProblem& inner, double penalty,
                   FailureHandler on_first_failure = {});

  [[nodiscard]] std::size_t dimension() const override { return inner_->dimension(); }
  [[nodiscard]] std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    return inner_->make_workspace();
  }
  [[nodiscard]] EvaluationResult evaluate(std::span<const double> x,
                                          EvaluationWorkspace& ws) const override;
  /// The inner problem's width.
  [[nodiscard]] std::size_t batch_width() const override { return inner_->batch_width(); }
  /// The inner problem's batch; should it throw (std::bad_alloc aside), each point is
  /// evaluated again on its own through `evaluate`, so exactly the failing points are
  /// contained. A non-finite cost is contained point by point.
  void evaluate_batch(std::span<const double> points, std::span<EvaluationResult> out,
                      EvaluationWorkspace& ws) const override;

  /// Evaluations contained so far (thrown or non-finite).
  [[nodiscard]] std::size_t failures() const noexcept { return failures_.load(); }
  [[nodiscard]] const EvaluationProblem& inner() const noexcept { return *inner_; }

 private:
  void contain(std::span<const double> x, std::string cause) const;

  const EvaluationProblem* inner_;
  double penalty_;
  FailureHandler on_first_failure_;
  mutable std::atomic<std::size_t> failures_{0};
};

}  // namespace vssga::core
