// A GA run over a problem whose evaluations sometimes throw or return NaN: the run completes,
// the failures are penalised and counted as diverged, and the result is the same for every
// thread count and across a restored state.
#include <doctest/doctest.h>

#include <climits>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "ga_test_support.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

namespace {

using namespace vssga;

/// The sphere, except that points with a Kv1 code in some bands throw or return NaN.
class Flaky final : public core::EvaluationProblem {
 public:
  [[nodiscard]] std::size_t dimension() const override { return sphere_.dimension(); }
  [[nodiscard]] std::unique_ptr<core::EvaluationWorkspace> make_workspace() const override {
    return sphere_.make_workspace();
  }
  [[nodiscard]] core::EvaluationResult evaluate(std::span<const double> x,
                                                core::EvaluationWorkspace& ws) const override {
    const int band = static_cast<int>(std::floor(x[1])) % 5;
    if (band == 0) throw std::runtime_error("integrator exploded");
    if (band == 1) return {std::numeric_limits<double>::quiet_NaN(), false};
    return sphere_.evaluate(x, ws);
  }

 private:
  ga::test::ShiftedSphere sphere_;
};

ga::GaState run(std::size_t threads, std::size_t* failures) {
  const Flaky flaky;
  const core::ContainedProblem problem(flaky, 1e3);
  core::BatchEvaluator evaluator(problem, threads);
  const ga::GeneticAlgorithm algorithm(ga::test::small_config(), problem, evaluator);
  ga::GaState state = algorithm.run();
  *failures = problem.failures();
  return state;
}

}  // namespace

TEST_CASE("contained run: throwing and NaN evaluations are penalised, counted, and deterministic") {
  std::size_t failures_1 = 0, failures_4 = 0;
  const ga::GaState one = run(1, &failures_1);
  const ga::GaState four = run(4, &failures_4);
  CHECK(failures_1 > 0);
  CHECK(failures_1 == failures_4);
  CHECK(ga::test::without_timing(one) == ga::test::without_timing(four));
  CHECK(one.penalized >= failures_1);  // failures count as diverged, with the real divergences
  CHECK(std::isfinite(one.best.result.cost));
  CHECK_FALSE(one.best.result.penalized);
  for (const ga::GenerationRecord& r : one.history) {
    CHECK(std::isfinite(r.pop_mean));
    CHECK(std::isfinite(r.pop_worst));
  }
}

TEST_CASE("check_compatible: an edited state is refused before step() uses it") {
  ga::test::ShiftedSphere sphere;
  core::BatchEvaluator evaluator(sphere, 1);
  const ga::GeneticAlgorithm algorithm(ga::test::small_config(), sphere, evaluator);
  const ga::GaState good = algorithm.initialize();
  CHECK_NOTHROW(algorithm.check_compatible(good));
  const auto refused = [&](const std::function<void(ga::GaState&)>& edit, const char* why) {
    ga::GaState state = good;
    edit(state);
    CHECK_THROWS_WITH_AS(algorithm.check_compatible(state),
                         (std::string("GaState does not fit the GA configuration: ") + why).c_str(),
                         std::invalid_argument);
    CHECK_THROWS_AS(algorithm.step(state), std::invalid_argument);
  };
  refused([](ga::GaState& s) { s.population[3].result.cost = std::nan(""); },
          "individual not finite");
  refused([](ga::GaState& s) { s.population[0].x[2] = INFINITY; }, "individual not finite");
  refused([](ga::GaState& s) { s.best.result.cost = std::nan(""); }, "best-so-far not finite");
  refused([](ga::GaState& s) { s.cache.begin()->second.cost = std::nan(""); },
          "cached cost not finite");
  refused([](ga::GaState& s) { s.stagnation.stagnant_generations = INT32_MAX; },
          "stagnation monitor state");
  refused([](ga::GaState& s) { s.history.clear(); },
          "history length (one record per generation run)");
  refused([](ga::GaState& s) { s.population.pop_back(); }, "population size");
  refused([](ga::GaState& s) { s.next_generation = 0; }, "not initialised (next_generation < 1)");
}
