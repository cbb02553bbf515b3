#include "vssga/core/contained_problem.hpp"

#include <fmt/format.h>

#include <cmath>
#include <new>
#include <utility>

#include "vssga/core/error.hpp"

namespace vssga::core {

ContainedProblem::ContainedProblem(const EvaluationProblem& inner, double penalty,
                                   FailureHandler on_first_failure)
    : inner_(&inner), penalty_(penalty), on_first_failure_(std::move(on_first_failure)) {
  if (!std::isfinite(penalty)) throw InputError("penalty", "a finite cost", format_number(penalty));
}

void ContainedProblem::contain(std::span<const double> x, std::string cause) const {
  // fetch_add returns the previous count: exactly one thread sees 0, whatever the schedule.
  if (failures_.fetch_add(1) == 0 && on_first_failure_) {
    try {
      on_first_failure_(
          EvaluationFailure{std::vector<double>(x.begin(), x.end()), std::move(cause)});
    } catch (...) {
      // A failing report (a logger that throws) must not undo the containment.
    }
  }
}

EvaluationResult ContainedProblem::evaluate(std::span<const double> x,
                                            EvaluationWorkspace& ws) const {
  EvaluationResult result;
  try {
    result = inner_->evaluate(x, ws);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    contain(x, e.what());
    return {penalty_, true};
  }
  if (!std::isfinite(result.cost)) {
    contain(x, fmt::format("non-finite cost ({})", result.cost));
    return {penalty_, true};
  }
  return result;
}

void ContainedProblem::evaluate_batch(std::span<const double> points,
                                      std::span<EvaluationResult> out,
                                      EvaluationWorkspace& ws) const {
  const std::size_t dim = dimension();
  bool thrown = false;
  try {
    inner_->evaluate_batch(points, out, ws);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception&) {
    thrown = true;  // which point failed: evaluate each on its own below
  }
  for (std::size_t i = 0; i < out.size(); ++i) {  // the real points: padding is not counted
    const auto x = points.subspan(i * dim, dim);
    if (thrown) {
      out[i] = evaluate(x, ws);
    } else if (!std::isfinite(out[i].cost)) {
      contain(x, fmt::format("non-finite cost ({})", out[i].cost));
      out[i] = {penalty_, true};
    }
  }
}

}  // namespace vssga::core
