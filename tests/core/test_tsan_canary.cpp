// A deliberate data race in an evaluation, behind the batch evaluator: proof that the TSan
// set-up (tests/tsan.supp, the annotations in batch_evaluator.cpp) still reports a race in our
// code when oneTBB runs it. Skipped in the normal suite; the tsan preset runs it on its own and
// passes only if ThreadSanitizer reports the race (tests/core/CMakeLists.txt).
#include <doctest/doctest.h>

#include <chrono>
#include <thread>

#include "vssga/core/batch_evaluator.hpp"

namespace {

using namespace vssga::core;

/// Every evaluation writes one shared member without synchronisation: a real race.
class RacyProblem final : public EvaluationProblem {
 public:
  std::size_t dimension() const override { return 1; }
  std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<EvaluationWorkspace>();
  }
  EvaluationResult evaluate(std::span<const double> x, EvaluationWorkspace&) const override {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // let every worker join in
    last_x = x[0];                                              // the race
    return {x[0], false};
  }
  mutable double last_x = 0;
};

}  // namespace

TEST_CASE("tsan canary: a race inside an evaluation is reported through oneTBB" * doctest::skip()) {
  const RacyProblem problem;
  BatchEvaluator evaluator(problem, 4);
  std::vector<double> points(64);
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = static_cast<double>(i);
  std::vector<EvaluationResult> out(points.size());
  evaluator.evaluate(points, out);
  CHECK(out[63].cost == 63);
}
