#pragma once
/// Lock-step evaluation: optimiser runs in their own threads that each ask for one point at a
/// time of the same function (pagmo's de, sade, sga, cmaes and xnes call problem::fitness point
/// by point) wait for each other, and the points they ask for meanwhile are evaluated together,
/// in SIMD lanes, by one of them. A scheduling change only: a point's result is the one the
/// run would have computed alone, bit for bit (EvaluationProblem::evaluate_batch's contract),
/// so every run's files are those of the run on its own.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/evaluation_problem.hpp"

namespace vssga::core {

class RendezvousProblem;

/// Where runs meet: one table per key, the key naming the function (two problems with the
/// same key must give every point the same result; app/tune's evaluation_key). Shared by the
/// runs of one process (a sweep's jobs); outlives every RendezvousProblem seated at it.
///
/// The rule: the points waiting at a table are evaluated as soon as every run seated there is
/// waiting, so no run waits for one that is busy elsewhere for long (a run takes its seat with
/// its first single evaluation and gives it up when its case ends and while it evaluates a
/// batch of its own). Points go to the problem in the
/// order the runs asked, which changes nothing: each result depends on its point alone.
class EvaluationRendezvous {
 public:
  EvaluationRendezvous() = default;
  EvaluationRendezvous(const EvaluationRendezvous&) = delete;
  EvaluationRendezvous& operator=(const EvaluationRendezvous&) = delete;

  /// Points evaluated so far in batches, and the batches: their ratio is the mean batch size
  /// (1: nobody met).
  [[nodiscard]] std::size_t points() const;
  [[nodiscard]] std::size_t batches() const;
  /// The runs waiting at the table of `key` now, their batch not yet begun.
  [[nodiscard]] std::size_t waiting(std::string_view key) const;

 private:
  friend class RendezvousProblem;
  struct Request;
  struct Table {
    std::size_t seated = 0;
    std::vector<Request*> waiting;
    bool evaluating = false;  // one batch of a table at a time
    /// Its runs' wake-up: a batch done, or a run gone; the other tables' runs sleep on.
    std::condition_variable changed;
  };

  mutable std::mutex mutex_;
  std::map<std::string, Table, std::less<>> tables_;
  std::size_t points_ = 0, batches_ = 0;
};

/// A run's seat: `own` (the run's contained problem) but for evaluate(), which waits at the
/// rendezvous's table of `key` and returns the result its batch gave the point. A point whose
/// batch threw or gave a non-finite cost is evaluated again by `own` in the asking thread, so
/// containment (the penalty, the failure count and its log) stays the run's own.
///
/// Thread-safety: made for one serial caller of evaluate(); a second evaluate() meanwhile
/// (a batch evaluator retrying a failed chunk point by point) evaluates on `own`, without the
/// rendezvous. evaluate_batch() may run concurrently.
class RendezvousProblem final : public EvaluationProblem {
 public:
  /// `threads` (>= 1): the threads a batch led by this run is evaluated on. `rendezvous` and
  /// `own` must outlive the seat.
  RendezvousProblem(EvaluationRendezvous& rendezvous, std::string key, const ContainedProblem& own,
                    std::size_t threads);
  ~RendezvousProblem() override;
  RendezvousProblem(const RendezvousProblem&) = delete;
  RendezvousProblem& operator=(const RendezvousProblem&) = delete;

  [[nodiscard]] std::size_t dimension() const override { return own_->dimension(); }
  [[nodiscard]] std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    return own_->make_workspace();
  }
  [[nodiscard]] std::size_t batch_width() const override { return own_->batch_width(); }
  [[nodiscard]] EvaluationResult evaluate(std::span<const double> x,
                                          EvaluationWorkspace& ws) const override;
  /// `own`'s batch; the seat is given up first (the next evaluate() takes it again), so the
  /// others do not wait while this run evaluates a batch of its own (an IPOP restart).
  void evaluate_batch(std::span<const double> points, std::span<EvaluationResult> out,
                      EvaluationWorkspace& ws) const override;

  /// Takes the seat now rather than at the first evaluate(): the others wait for this run
  /// from here on (a caller that knows its runs start together makes their batches full).
  void join() const;
  /// Gives up the seat (the run asks for no more single points: its case ended), so the
  /// others no longer wait for it; the next evaluate() takes it again. Idempotent.
  void leave() const;

 private:
  /// This run's table, its seat taken if it had none (the rendezvous's mutex held).
  EvaluationRendezvous::Table& sit() const;
  /// What became of a batch: evaluated, or to be evaluated by each run on its own, or the
  /// error every run of it rethrows.
  struct Outcome {
    bool each_on_its_own = false;
    std::exception_ptr error;
  };
  /// Evaluates batch_ (taken off the table; the lock released) into results_ with this run's
  /// evaluator.
  [[nodiscard]] Outcome lead() const;

  EvaluationRendezvous* rendezvous_;
  std::string key_;
  const ContainedProblem* own_;
  /// Over own's inner problem: a batch's failures are contained by each run itself.
  mutable BatchEvaluator evaluator_;
  mutable bool seated_ = false;  // guarded by the rendezvous's mutex
  mutable std::atomic<bool> asking_{false};
  /// The leader's scratch: the requests of its batch, their points and results.
  mutable std::vector<EvaluationRendezvous::Request*> batch_;
  mutable std::vector<double> points_;
  mutable std::vector<EvaluationResult> results_;
};

}  // namespace vssga::core
