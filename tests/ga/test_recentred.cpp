/// The two readings of the narrowed space (docs/METHOD.md section 6): "confined" intersects the
/// box around the best with the original space, "recentred" only with hard limits.

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <vector>

#include "ga_test_support.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

using namespace vssga::ga;
using vssga::core::BatchEvaluator;
using vssga::core::InputError;

namespace {

/// A sphere whose minimum lies past the upper Kp bound (Kp = 60000 > 35000), like the real
/// problem, whose Ev keeps falling past the bound (issue 11).
class BeyondTheBound : public vssga::core::EvaluationProblem {
 public:
  [[nodiscard]] std::size_t dimension() const override { return 12; }
  [[nodiscard]] std::unique_ptr<vssga::core::EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<vssga::core::EvaluationWorkspace>();
  }
  [[nodiscard]] vssga::core::EvaluationResult evaluate(
      std::span<const double> x, vssga::core::EvaluationWorkspace&) const override {
    const std::vector<double> target = test::six_and_six(120.0, 60000.0);
    const std::vector<double> scale = test::six_and_six(170.0, 34000.0);
    double cost = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double d = (x[i] - target[i]) / scale[i];
      cost += d * d;
    }
    return {cost, false};
  }
};

std::vector<Interval> hard_limits() {
  std::vector<Interval> limits(6, Interval{1.0, 1e5});
  limits.insert(limits.end(), 6, Interval{1.0, 1e7});
  return limits;
}

GaConfig recentred_config() {
  GaConfig config = test::small_config();
  config.generations = 40;
  config.stagnation.mode = NarrowingMode::Recentred;
  config.stagnation.hard_limits = hard_limits();
  return config;
}

GaState run(const GaConfig& config) {
  const BeyondTheBound problem;
  BatchEvaluator evaluator(problem, 2);
  const GeneticAlgorithm ga(config, problem, evaluator);
  return ga.run();
}

bool bits_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double u, double v) {
           return std::bit_cast<std::uint64_t>(u) == std::bit_cast<std::uint64_t>(v);
         });
}

}  // namespace

TEST_CASE("recentred_around centres on the point and stops only at the hard limits") {
  const std::vector<Interval> limits{{1.0, 100.0}, {1.0, 1e7}};
  const std::vector<int> bits{8, 16};
  const std::vector<double> center{95.0, 35000.0};
  const std::vector<double> half{10.0, 10000.0};
  const SearchSpace s = SearchSpace::recentred_around(center, half, limits, bits);
  CHECK(s.interval(0) == Interval{85.0, 100.0});
  CHECK(s.interval(1) == Interval{25000.0, 45000.0});
  CHECK(s.bits(0) == 8);
  CHECK(s.bits(1) == 16);
  const std::vector<double> outside{200.0, 35000.0};
  CHECK_THROWS_WITH_AS(
      (void)SearchSpace::recentred_around(outside, half, limits, bits),
      "center[0]: expected a value whose interval +/- 10 overlaps the hard limits [1, 100], "
      "found 200",
      InputError);
  CHECK_THROWS_WITH_AS((void)SearchSpace::recentred_around(center, half, {limits.data(), 1}, bits),
                       "hard_limits: expected 2 intervals, found 1", InputError);
  const SearchSpace original({{50.0, 220.0}, {1000.0, 35000.0}}, {8, 16});
  CHECK(original.count_outside(std::vector<double>{220.0, 35000.0}) == 0);
  CHECK(original.count_outside(std::vector<double>{221.0, 45000.0}) == 2);
}

TEST_CASE("recentring leaves the original space at an elite on the bound") {
  const GaConfig config = recentred_config();
  const GaState state = run(config);
  const SearchSpace& original = config.space;
  bool left_at_bound = false;
  for (const Transition& t : state.transitions) {
    if (t.to != VssState::Narrowed) continue;
    // Every narrowed space is [best_i - h_i, best_i + h_i] within the hard limits, whatever
    // the original space, centred on the best-so-far of that generation.
    const std::vector<double>& best =
        state.history.at(static_cast<std::size_t>(t.generation)).best_x;
    for (std::size_t i = 0; i < 12; ++i) {
      const double h = config.stagnation.half_widths[i];
      const Interval& limit = config.stagnation.hard_limits[i];
      CHECK(t.space_after.interval(i) ==
            Interval{std::max(limit.lo, best[i] - h), std::min(limit.hi, best[i] + h)});
      if (best[i] == original.interval(i).hi) {
        CHECK(t.space_after.interval(i).hi == original.interval(i).hi + h);
        left_at_bound = true;
      }
    }
  }
  CHECK(left_at_bound);
  // The run climbs past the bound: the best Kp lies outside the original space, and beats
  // every point of it that the confined run finds.
  CHECK(original.count_outside(state.best.x) > 0);
  GaConfig confined = config;
  confined.stagnation.mode = NarrowingMode::Confined;
  const GaState confined_state = run(confined);
  for (const GenerationRecord& r : confined_state.history) {
    CHECK(original.count_outside(r.best_x) == 0);
  }
  CHECK(state.best.result.cost < confined_state.best.result.cost);
}

TEST_CASE("the best-so-far survives the return to NORMAL, and the next narrowing centres on it") {
  const GaConfig config = recentred_config();
  const GaState state = run(config);
  bool returned_outside = false;
  for (std::size_t k = 0; k < state.transitions.size(); ++k) {
    const Transition& t = state.transitions[k];
    if (t.to != VssState::Normal) continue;
    const auto g = static_cast<std::size_t>(t.generation);
    const GenerationRecord& at = state.history.at(g);
    const GenerationRecord& before = state.history.at(g - 1);
    CHECK(at.space == config.space);  // the original space returns
    CHECK(at.best_cost <= before.best_cost);
    if (config.space.count_outside(at.best_x) == 0) continue;
    returned_outside = true;
    // Its real gains are kept although the space no longer contains them.
    CHECK(!config.space.contains(at.best_x));
    if (k + 1 < state.transitions.size()) {
      const Transition& next = state.transitions[k + 1];
      const GenerationRecord& centre = state.history.at(static_cast<std::size_t>(next.generation));
      for (std::size_t i = 0; i < 12; ++i) {
        const double h = config.stagnation.half_widths[i];
        const Interval& limit = config.stagnation.hard_limits[i];
        CHECK(next.space_after.interval(i) == Interval{std::max(limit.lo, centre.best_x[i] - h),
                                                       std::min(limit.hi, centre.best_x[i] + h)});
      }
    }
  }
  CHECK(returned_outside);
  // The final state holds the same best as the last record, outside the original space.
  CHECK(bits_equal(state.best.x, state.history.back().best_x));
  CHECK(std::bit_cast<std::uint64_t>(state.best.result.cost) ==
        std::bit_cast<std::uint64_t>(state.history.back().best_cost));
  // A resumed copy continues bit for bit across a return with the best outside.
  const BeyondTheBound problem;
  BatchEvaluator evaluator(problem, 1);
  const GeneticAlgorithm ga(config, problem, evaluator);
  GaState partial = ga.initialize();
  for (int g = 0; g < 20; ++g) ga.step(partial);
  GaState copy = partial;
  ga.resume(copy);
  CHECK(test::without_timing(copy) == test::without_timing(state));
}

TEST_CASE("confined mode ignores the hard limits: the run is today's, bit for bit") {
  GaConfig today = test::small_config();
  GaConfig with_limits = today;
  with_limits.stagnation.mode = NarrowingMode::Confined;
  with_limits.stagnation.hard_limits = hard_limits();
  CHECK(test::without_timing(run(today)) == test::without_timing(run(with_limits)));
}

TEST_CASE("recentred settings are validated with field names") {
  GaConfig config = recentred_config();
  CHECK_NOTHROW(config.validate());
  config.stagnation.hard_limits.pop_back();
  CHECK_THROWS_WITH_AS(config.validate(),
                       "stagnation.hard_limits: expected 12 intervals (one per gene), found 11",
                       InputError);
  config = recentred_config();
  config.stagnation.hard_limits[7].hi = 20000.0;
  CHECK_THROWS_WITH_AS(config.validate(),
                       "stagnation.hard_limits[7].hi: expected a limit >= the original upper "
                       "bound 35000, found 20000",
                       InputError);
  config = recentred_config();
  config.stagnation.hard_limits[2].lo = 60.0;
  CHECK_THROWS_WITH_AS(config.validate(),
                       "stagnation.hard_limits[2].lo: expected a limit <= the original lower "
                       "bound 50, found 60",
                       InputError);
  config = recentred_config();
  config.stagnation.hard_limits[0].hi = INFINITY;
  CHECK_THROWS_WITH_AS(config.validate(),
                       "stagnation.hard_limits[0].hi: expected a finite value greater than lo = "
                       "1, found inf",
                       InputError);
  config = recentred_config();
  config.stagnation.hard_limits.clear();
  config.stagnation.mode = NarrowingMode::Confined;  // unused then
  CHECK_NOTHROW(config.validate());
  CHECK(to_string(NarrowingMode::Recentred) == "recentred");
  CHECK(to_string(NarrowingMode::Confined) == "confined");
}
