#pragma once
// The pagmo side of the tuning problem (private to the baselines room): the problem pagmo
// optimises (TuningUdp) and its batch evaluator (TuningBfe) over vssga's EvaluationProblem and
// BatchEvaluator, sharing one Context that counts the budget, keeps the best-so-far and records
// (or, on a resume, replays) every cost pagmo is given.

#include <cstdint>
#include <limits>
#include <memory>
#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "vssga/app/io/fnv1a.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/evaluation_problem.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

namespace vssga::app::pagmo_adapter {

/// Thrown before an evaluation that would exceed the budget; ends the run.
struct BudgetReached : std::runtime_error {
  BudgetReached() : std::runtime_error("evaluation budget reached") {}
};

/// What every copy pagmo makes of the problem shares: the problem, its evaluator, the serial
/// workspace, the evaluation count against the budget, the best-so-far, and the costs pagmo
/// was given after generation 0, which with the seeds are all a resume needs (see PagmoCase).
struct Context {
  const core::EvaluationProblem* problem = nullptr;
  core::BatchEvaluator* evaluator = nullptr;
  std::unique_ptr<core::EvaluationWorkspace> workspace;
  pagmo::vector_double lower, upper;
  std::size_t evaluations = 0;
  std::size_t limit = std::numeric_limits<std::size_t>::max();
  std::size_t penalized = 0;
  int generation = 0;
  ga::BestSoFar best;
  bool has_best = false;
  std::vector<core::EvaluationResult> results;  // the batch path's output
  /// Every cost handed to pagmo after generation 0, in the order it asked for them.
  std::vector<double> costs;
  /// FNV-1a of the bit patterns of every point pagmo asked for after generation 0.
  std::uint64_t points_hash = kFnv1a64Start;
  /// While a resume replays the saved run: costs[0, replay_end) are handed back from `costs`
  /// instead of simulated, and `replayed` of them have been.
  bool replaying = false;
  std::size_t replay_end = 0, replayed = 0;

  /// Throws BudgetReached when `n` more evaluations would exceed the budget (`limit`).
  void reserve(std::size_t n) const;
  /// Adds the bit patterns of a point pagmo asked for to points_hash.
  void hash_point(std::span<const double> x);
  /// The next `n` saved costs, for a replay; pagmo asking for more than the run it replays
  /// did means it does not retrace that run.
  std::span<const double> replay(std::size_t n);
  /// Counts one evaluation; the best-so-far changes only on a strictly lower cost, points
  /// taken in order (a batch in index order), as in the GA.
  void record(std::span<const double> x, const core::EvaluationResult& r);
};

/// The pagmo problem (a UDP): minimise Ev over the box of the original search space.
struct TuningUdp {
  std::shared_ptr<Context> context;

  [[nodiscard]] pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    Context& c = *context;
    c.reserve(1);
    c.hash_point(x);
    if (c.replaying) return {c.replay(1)[0]};
    const core::EvaluationResult r = c.problem->evaluate(x, *c.workspace);
    c.record(x, r);
    return {r.cost};
  }
  [[nodiscard]] std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {context->lower, context->upper};
  }
  [[nodiscard]] std::string get_name() const { return "vssga gain tuning (Ev)"; }
  /// One serial workspace: pagmo must not call fitness from several threads.
  [[nodiscard]] pagmo::thread_safety get_thread_safety() const {
    return pagmo::thread_safety::none;
  }
};

/// The pagmo batch evaluator (a UDBFE) over core::BatchEvaluator: a generation in parallel
/// and in SIMD lanes, results in input order, so identical to the serial path bit for bit.
struct TuningBfe {
  [[nodiscard]] pagmo::vector_double operator()(const pagmo::problem& p,
                                                const pagmo::vector_double& dvs) const;
  [[nodiscard]] std::string get_name() const { return "vssga core::BatchEvaluator"; }
};

/// A fresh Context over `problem` and `evaluator`, the box [lower, upper] pagmo searches.
std::shared_ptr<Context> make_context(const core::EvaluationProblem& problem,
                                      core::BatchEvaluator& evaluator,
                                      std::span<const double> lower, std::span<const double> upper);

}  // namespace vssga::app::pagmo_adapter
