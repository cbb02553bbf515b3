#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "ga_test_support.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"
#include "vssga/ga/encoding.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

using namespace vssga::ga;
using vssga::core::BatchEvaluationError;
using vssga::core::BatchEvaluator;
using vssga::core::InputError;

namespace {

/// Individuals of `population` ordered by (cost, index).
std::vector<Individual> ranked(const std::vector<Individual>& population) {
  std::vector<std::size_t> order(population.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return population[a].result.cost < population[b].result.cost;
  });
  std::vector<Individual> out;
  for (const std::size_t i : order) out.push_back(population[i]);
  return out;
}

bool bits_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double u, double v) {
           return std::bit_cast<std::uint64_t>(u) == std::bit_cast<std::uint64_t>(v);
         });
}

/// Runs `config` to the end with `threads` workers.
GaState run_with(const GaConfig& config, std::size_t threads) {
  const test::ShiftedSphere problem;
  BatchEvaluator evaluator(problem, threads);
  const GeneticAlgorithm ga(config, problem, evaluator);
  return ga.run();
}

}  // namespace

TEST_CASE("generation 0: individual 0 is the centre exactly, the others lie in the box and space") {
  GaConfig config = test::small_config();
  config.initial_center = test::six_and_six(200.3, 10000.7);     // off the grid on purpose
  config.initial_half_widths = test::six_and_six(30.0, 5000.0);  // Kv box crosses 220: clipped
  const test::ShiftedSphere problem;
  BatchEvaluator evaluator(problem, 2);
  const GeneticAlgorithm ga(config, problem, evaluator);
  const GaState state = ga.initialize();

  REQUIRE(state.population.size() == 20);
  CHECK(bits_equal(state.population[0].x, config.initial_center));
  CHECK(state.population[0].genome == encode(config.initial_center, config.space));

  bool in_box = true;
  bool in_space = true;
  bool on_grid = true;
  bool clipped_somewhere = false;
  for (std::size_t i = 1; i < state.population.size(); ++i) {
    const Individual& ind = state.population[i];
    in_space = in_space && config.space.contains(ind.x);
    on_grid = on_grid && bits_equal(ind.x, decode(ind.genome, config.space));
    for (std::size_t j = 0; j < 12; ++j) {
      const double half_step = 0.5 * config.space.step(j);
      in_box = in_box && std::fabs(ind.x[j] - config.initial_center[j]) <=
                             config.initial_half_widths[j] + half_step;
      clipped_somewhere = clipped_somewhere || ind.x[j] == 220.0;
    }
  }
  CHECK(in_box);
  CHECK(in_space);
  CHECK(on_grid);
  CHECK(clipped_somewhere);
  CHECK(state.next_generation == 1);
  REQUIRE(state.history.size() == 1);
  CHECK(state.history[0].generation == 0);
  CHECK(state.history[0].evaluations == 20);
}

TEST_CASE("elites survive unchanged and the population keeps its size (odd child count)") {
  GaConfig config = test::small_config();
  config.stagnation.enabled = false;  // no re-encoding: elites must be identical as a whole
  config.elites = 5;                  // 15 children: the last pair gives one child
  const test::ShiftedSphere problem;
  BatchEvaluator evaluator(problem, 2);
  const GeneticAlgorithm ga(config, problem, evaluator);
  GaState state = ga.initialize();
  for (int g = 1; g <= 6; ++g) {
    CAPTURE(g);
    const std::vector<Individual> before = ranked(state.population);
    ga.step(state);
    REQUIRE(state.population.size() == 20);
    for (std::size_t k = 0; k < 5; ++k) CHECK(state.population[k] == before[k]);
  }
}

TEST_CASE("the best-so-far never worsens and is the best point ever evaluated") {
  const GaState state = run_with(test::small_config(), 2);
  REQUIRE(state.history.size() == 16);
  double lowest_seen = INFINITY;
  for (std::size_t g = 0; g < state.history.size(); ++g) {
    const GenerationRecord& r = state.history[g];
    CAPTURE(g);
    CHECK(r.generation == static_cast<int>(g));
    if (g > 0) CHECK(r.best_cost <= state.history[g - 1].best_cost);
    CHECK(r.best_cost <= r.pop_best);
    CHECK(r.pop_best <= r.pop_median);
    CHECK(r.pop_median <= r.pop_worst);
    lowest_seen = std::min(lowest_seen, r.pop_best);
  }
  CHECK(state.best.result.cost == lowest_seen);
  CHECK(state.best.result == state.cache.at(cache_key(state.best.x)));
  CHECK(state.history.back().best_x == state.best.x);
  CHECK(state.history[state.best.generation].best_cost == state.best.result.cost);
  CHECK(state.best.result.cost < state.history[0].best_cost);  // the GA does improve
}

TEST_CASE("a stagnant run cycles the space on W and T and re-encodes within half a step") {
  GaConfig config = test::small_config();
  config.stagnation.window_generations = 2;
  config.stagnation.narrowed_generations = 3;
  const test::FlatProblem problem;
  BatchEvaluator evaluator(problem, 2);
  const GeneticAlgorithm ga(config, problem, evaluator);
  GaState state = ga.initialize();
  std::vector<int> transition_generations;
  while (!ga.finished(state)) {
    const std::vector<Individual> before = ranked(state.population);
    const std::size_t transitions_before = state.transitions.size();
    ga.step(state);
    if (state.transitions.size() == transitions_before) continue;
    const Transition& t = state.transitions.back();
    transition_generations.push_back(t.generation);
    CAPTURE(t.generation);
    CHECK(state.space == t.space_after);
    CHECK(state.history.back().vss_state == t.to);
    bool within_half_step = true;
    for (const Individual& ind : state.population) {
      const std::vector<double> back = decode(ind.genome, state.space);
      const std::vector<double> clamped = state.space.clamp(ind.x);
      for (std::size_t j = 0; j < 12; ++j) {
        within_half_step = within_half_step && std::fabs(back[j] - clamped[j]) <=
                                                   0.5 * state.space.step(j) * (1 + 1e-9);
      }
    }
    CHECK(within_half_step);
    for (std::size_t k = 0; k < config.elites; ++k) {  // exact real gains kept
      CHECK(bits_equal(state.population[k].x, before[k].x));
      CHECK(state.population[k].result == before[k].result);
    }
  }
  // Narrow after 2 stagnant generations, restore after 3 narrowed ones, and again.
  CHECK(transition_generations == std::vector<int>{2, 5, 7, 10, 12, 15});
  REQUIRE(state.transitions.size() == 6);
  CHECK(state.transitions[0].to == VssState::Narrowed);
  CHECK(state.transitions[1].space_after == config.space);
  CHECK(state.transitions[0].space_after ==
        SearchSpace::narrowed_around(state.best.x, config.stagnation.half_widths, config.space));
}

TEST_CASE("the whole GA is bit-identical for 1, 2 and 4 threads and on a repeat") {
  const GaConfig config = test::small_config();
  const GaState reference = test::without_timing(run_with(config, 1));
  REQUIRE(reference.transitions.size() >= 2);  // the run goes through the VSS path
  CHECK(test::without_timing(run_with(config, 2)) == reference);
  CHECK(test::without_timing(run_with(config, 4)) == reference);
  CHECK(test::without_timing(run_with(config, 1)) == reference);

  GaConfig other_seed = config;
  other_seed.seed = 54321;
  CHECK_FALSE(test::without_timing(run_with(other_seed, 1)) == reference);
}

TEST_CASE("resuming from a copy of the state after generation 5 reproduces the whole run") {
  const GaConfig config = test::small_config();
  const GaState uninterrupted = test::without_timing(run_with(config, 2));

  GaState checkpoint;
  {
    const test::ShiftedSphere problem;
    BatchEvaluator evaluator(problem, 1);
    const GeneticAlgorithm ga(config, problem, evaluator);
    GaState state = ga.initialize();
    while (state.next_generation <= 5) ga.step(state);
    checkpoint = state;  // everything else (GA, evaluator, problem) is discarded
  }
  REQUIRE(checkpoint.history.size() == 6);
  REQUIRE(uninterrupted.transitions.size() >= 1);
  REQUIRE(uninterrupted.transitions.front().generation > 5);  // a change of space after resuming
  const test::ShiftedSphere problem;
  BatchEvaluator evaluator(problem, 4);
  const GeneticAlgorithm ga(config, problem, evaluator);
  ga.resume(checkpoint);
  CHECK(test::without_timing(checkpoint) == uninterrupted);
}

TEST_CASE("cache hits are counted, and cached results are the evaluated ones") {
  const GaConfig config = test::small_config();
  test::ShiftedSphere problem;
  problem.penalty_above = 205.0;  // some penalized points too
  BatchEvaluator evaluator(problem, 2);
  const GeneticAlgorithm ga(config, problem, evaluator);
  std::size_t observed = 0;
  const GaState state = ga.run([&](const GenerationRecord&) { ++observed; });

  CHECK(observed == 16);
  CHECK(static_cast<std::size_t>(problem.calls.load()) == state.evaluations);
  CHECK(state.cache.size() == state.evaluations);  // each point evaluated once
  CHECK(state.evaluations + state.cache_hits == 20 + 15 * (20 - 3));
  CHECK(state.cache_hits > 0);
  std::size_t evaluations = 0;
  std::size_t hits = 0;
  std::size_t penalized = 0;
  for (const GenerationRecord& r : state.history) {
    evaluations += r.evaluations;
    hits += r.cache_hits;
    penalized += r.penalized;
  }
  CHECK(evaluations == state.evaluations);
  CHECK(hits == state.cache_hits);
  CHECK(penalized == state.penalized);
  std::size_t penalized_entries = 0;
  for (const auto& [key, result] : state.cache) {
    penalized_entries += result.penalized ? 1 : 0;
    // A cached result is exactly what the problem returns for that point.
    vssga::core::EvaluationWorkspace ws;
    CHECK(result == problem.evaluate(point_of(key), ws));
  }
  CHECK(penalized_entries == state.penalized);
  CHECK(state.penalized > 0);
  for (const Individual& ind : state.population)
    CHECK(ind.result == state.cache.at(cache_key(ind.x)));
}

TEST_CASE("without variation every child is a cache hit") {
  GaConfig config = test::small_config();
  config.crossover_probability = 0.0;
  config.mutation_probability = 0.0;
  config.stagnation.enabled = false;
  test::ShiftedSphere problem;
  BatchEvaluator evaluator(problem, 2);
  const GeneticAlgorithm ga(config, problem, evaluator);
  const GaState state = ga.run();
  for (std::size_t g = 1; g < state.history.size(); ++g) {
    CAPTURE(g);
    CHECK(state.history[g].evaluations == 0);
    CHECK(state.history[g].cache_hits == 17);
  }
  CHECK(problem.calls.load() == static_cast<long>(state.history[0].evaluations));
}

TEST_CASE("a failed evaluation leaves the state unchanged and the step can be retried") {
  const GaConfig config = test::small_config();
  test::ShiftedSphere problem;
  BatchEvaluator evaluator(problem, 2);
  const GeneticAlgorithm ga(config, problem, evaluator);
  GaState state = ga.initialize();
  ga.step(state);
  const GaState before = state;
  problem.fail = true;
  CHECK_THROWS_WITH_AS(ga.step(state), doctest::Contains("failed: armed failure"),
                       BatchEvaluationError);
  CHECK(state == before);
  problem.fail = false;
  ga.resume(state);
  CHECK(test::without_timing(state) == test::without_timing(run_with(config, 1)));
}

TEST_CASE("misuse of the GA is refused with clear errors") {
  const GaConfig config = test::small_config();
  const test::ShiftedSphere problem;
  BatchEvaluator evaluator(problem, 1);
  const GeneticAlgorithm ga(config, problem, evaluator);

  GaState done = ga.run();
  CHECK(ga.finished(done));
  CHECK_THROWS_WITH_AS(ga.step(done),
                       "GeneticAlgorithm::step: the run is finished (15 of 15 generations done)",
                       std::logic_error);

  GaState wrong = ga.initialize();
  wrong.population.pop_back();
  CHECK_THROWS_WITH_AS(ga.step(wrong), "GaState does not fit the GA configuration: population size",
                       std::invalid_argument);

  GaConfig small_space = config;
  small_space.space = SearchSpace({{0.0, 1.0}}, {8});
  small_space.initial_center = {0.5};
  small_space.initial_half_widths = {0.1};
  small_space.stagnation.half_widths = {0.1};
  CHECK_THROWS_WITH_AS(GeneticAlgorithm(small_space, problem, evaluator),
                       "space: expected 12 genes (the problem's dimension), found 1", InputError);

  const test::ShiftedSphere other_problem;
  CHECK_THROWS_WITH_AS(GeneticAlgorithm(config, other_problem, evaluator),
                       "GeneticAlgorithm: the evaluator evaluates a different problem",
                       std::invalid_argument);

  GaConfig invalid = config;
  invalid.generations = 0;
  CHECK_THROWS_AS(GeneticAlgorithm(invalid, problem, evaluator), InputError);
}
