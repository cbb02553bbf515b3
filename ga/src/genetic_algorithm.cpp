#include "vssga/ga/genetic_algorithm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>

#include "vssga/core/error.hpp"
#include "vssga/core/statistics.hpp"
#include "vssga/ga/encoding.hpp"
#include "vssga/ga/operators.hpp"

namespace vssga::ga {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Indices of the population ordered by (cost, index): the total order the method ranks by.
std::vector<std::size_t> ranking(const std::vector<Individual>& population) {
  std::vector<std::size_t> order(population.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double ca = population[a].result.cost;
    const double cb = population[b].result.cost;
    return ca < cb || (ca == cb && a < b);
  });
  return order;
}

Individual decoded_individual(Genome genome, const SearchSpace& space) {
  std::vector<double> x = decode(genome, space);
  return Individual{std::move(genome), std::move(x), {}};
}

/// Replaces `best` by the first individual (in index order) with a strictly lower cost.
void update_best(BestSoFar& best, const std::vector<Individual>& population, int generation) {
  for (const Individual& ind : population) {
    if (ind.result.cost < best.result.cost) {
      best = BestSoFar{ind.x, ind.result, generation};
    }
  }
}

}  // namespace

struct GeneticAlgorithm::BatchCounts {
  std::size_t evaluations = 0;
  std::size_t cache_hits = 0;
  std::size_t penalized = 0;
};

GeneticAlgorithm::GeneticAlgorithm(GaConfig config, const core::EvaluationProblem& problem,
                                   core::BatchEvaluator& evaluator)
    : config_(std::move(config)), evaluator_(&evaluator), streams_(config_.seed) {
  config_.validate();
  if (&evaluator.problem() != &problem) {
    throw std::invalid_argument("GeneticAlgorithm: the evaluator evaluates a different problem");
  }
  const std::size_t dim = config_.space.dimension();
  if (problem.dimension() != dim || evaluator.dimension() != dim) {
    throw core::InputError("space",
                           fmt::format("{} genes (the problem's dimension)", problem.dimension()),
                           fmt::format("{}", dim));
  }
}

bool GeneticAlgorithm::finished(const GaState& state) const noexcept {
  return state.next_generation > config_.generations;
}

GeneticAlgorithm::BatchCounts GeneticAlgorithm::evaluate_through_cache(
    std::vector<Individual>& individuals, const EvaluationCache& cache,
    EvaluationCache& new_entries) const {
  BatchCounts counts;
  const std::size_t dim = config_.space.dimension();
  // For every individual: where its result comes from. A point new to this batch gets a slot
  // in `points`; a repeat within the batch reuses that slot (a hit, like a cached point).
  constexpr std::size_t kFromCache = static_cast<std::size_t>(-1);
  std::vector<std::size_t> slot_of(individuals.size(), kFromCache);
  std::map<CacheKey, std::size_t> pending;
  std::vector<double> points;
  for (std::size_t i = 0; i < individuals.size(); ++i) {
    CacheKey key = cache_key(individuals[i].x);
    if (const auto hit = cache.find(key); hit != cache.end()) {
      individuals[i].result = hit->second;
      ++counts.cache_hits;
      continue;
    }
    const auto [it, inserted] = pending.try_emplace(std::move(key), pending.size());
    if (!inserted) ++counts.cache_hits;
    slot_of[i] = it->second;
    if (inserted) points.insert(points.end(), individuals[i].x.begin(), individuals[i].x.end());
  }

  std::vector<core::EvaluationResult> results(points.size() / dim);
  evaluator_->evaluate(points, results);
  counts.evaluations = results.size();
  for (const core::EvaluationResult& r : results) counts.penalized += r.penalized ? 1 : 0;

  for (std::size_t i = 0; i < individuals.size(); ++i) {
    if (slot_of[i] != kFromCache) individuals[i].result = results[slot_of[i]];
  }
  for (auto& [key, slot] : pending) new_entries.emplace(key, results[slot]);
  return counts;
}

void GeneticAlgorithm::check_compatible(const GaState& state) const {
  const auto fail = [](std::string_view what) {
    throw std::invalid_argument(fmt::format("GaState does not fit the GA configuration: {}", what));
  };
  if (state.next_generation < 1) fail("not initialised (next_generation < 1)");
  if (state.population.size() != config_.population) fail("population size");
  if (state.space.dimension() != config_.space.dimension() ||
      state.space.total_bits() != config_.space.total_bits()) {
    fail("search space layout");
  }
  if (!std::equal(state.space.bits().begin(), state.space.bits().end(),
                  config_.space.bits().begin())) {
    fail("gene bit widths");
  }
  if (state.best.x.size() != config_.space.dimension()) fail("best-so-far dimension");
  // A restored state may have been edited: NaN costs would break the ranking's strict weak
  // order (std::sort may then run out of bounds), counters near INT_MAX would overflow.
  const auto finite = [](std::span<const double> values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  };
  if (!std::isfinite(state.best.result.cost) || !finite(state.best.x))
    fail("best-so-far not finite");
  for (const Individual& ind : state.population) {
    if (ind.genome.size() != config_.space.total_bits()) fail("genome length");
    if (ind.x.size() != config_.space.dimension()) fail("individual dimension");
    if (!std::isfinite(ind.result.cost) || !finite(ind.x)) fail("individual not finite");
  }
  for (const auto& [key, result] : state.cache) {
    if (!std::isfinite(result.cost)) fail("cached cost not finite");
  }
  const auto counter_ok = [](int n) { return n >= 0 && n <= GaConfig::kMaxGenerations; };
  if (!counter_ok(state.stagnation.stagnant_generations) ||
      !counter_ok(state.stagnation.narrowed_generations) ||
      !std::isfinite(state.stagnation.reference_best_cost)) {
    fail("stagnation monitor state");
  }
  if (state.history.size() != static_cast<std::size_t>(state.next_generation)) {
    fail("history length (one record per generation run)");
  }
}

GaState GeneticAlgorithm::initialize(const Observer& observer) const {
  const auto start = Clock::now();
  const SearchSpace& space = config_.space;
  const std::size_t dim = space.dimension();

  GaState state;
  state.space = space;
  state.population.reserve(config_.population);
  // Individual 0 is the manual tuning itself, exact, so the result is never worse than it.
  state.population.push_back(
      Individual{encode(config_.initial_center, space), config_.initial_center, {}});
  std::vector<double> draw(dim);
  for (std::size_t i = 1; i < config_.population; ++i) {
    core::Rng rng = streams_.stream(rng_purpose::kInit, 0, i);
    for (std::size_t j = 0; j < dim; ++j) {
      const double c = config_.initial_center[j];
      const double h = config_.initial_half_widths[j];
      draw[j] = rng.uniform(c - h, c + h);  // encode() below clips it to the space
    }
    state.population.push_back(decoded_individual(encode(draw, space), space));
  }

  EvaluationCache new_entries;
  const BatchCounts counts = evaluate_through_cache(state.population, state.cache, new_entries);
  state.cache = std::move(new_entries);
  state.evaluations = counts.evaluations;
  state.cache_hits = counts.cache_hits;
  state.penalized = counts.penalized;

  const Individual& first_best = state.population[ranking(state.population).front()];
  state.best = BestSoFar{first_best.x, first_best.result, 0};
  state.stagnation = StagnationMonitor::initial_state(state.best.result.cost);
  state.next_generation = 1;

  std::vector<double> costs(state.population.size());
  for (std::size_t i = 0; i < costs.size(); ++i) costs[i] = state.population[i].result.cost;
  const core::Summary summary = core::summarize(costs);
  state.history.push_back(GenerationRecord{.generation = 0,
                                           .best_cost = state.best.result.cost,
                                           .best_x = state.best.x,
                                           .pop_best = summary.min,
                                           .pop_mean = summary.mean,
                                           .pop_median = summary.median,
                                           .pop_worst = summary.max,
                                           .vss_state = state.stagnation.state,
                                           .space = state.space,
                                           .evaluations = counts.evaluations,
                                           .cache_hits = counts.cache_hits,
                                           .penalized = counts.penalized,
                                           .wall_time_s = seconds_since(start)});
  if (observer) observer(state.history.back());
  return state;
}

void GeneticAlgorithm::step(GaState& state, const Observer& observer) const {
  if (finished(state)) {
    throw std::logic_error(
        fmt::format("GeneticAlgorithm::step: the run is finished ({} of {} "
                    "generations done)",
                    state.next_generation - 1, config_.generations));
  }
  check_compatible(state);
  const auto start = Clock::now();
  const int generation = state.next_generation;
  const std::size_t pop_size = config_.population;
  const std::size_t child_count = pop_size - config_.elites;

  // Everything is built in locals and committed at the end, so a failed evaluation leaves
  // `state` untouched (strong guarantee; the step can be retried or the run checkpointed).
  std::vector<double> costs(pop_size);
  for (std::size_t i = 0; i < pop_size; ++i) costs[i] = state.population[i].result.cost;
  const std::vector<std::size_t> order = ranking(state.population);

  std::vector<Individual> children;
  children.reserve(child_count + 1);
  for (std::size_t pair = 0; children.size() < child_count; ++pair) {
    core::Rng rng =
        streams_.stream(rng_purpose::kBreed, static_cast<std::uint64_t>(generation), pair);
    const std::size_t mother = tournament_select(costs, config_.tournament_size, rng);
    const std::size_t father = tournament_select(costs, config_.tournament_size, rng);
    Genome a = state.population[mother].genome;
    Genome b = state.population[father].genome;
    // Draw the crossover decision unconditionally so the later draws of the pair sit at the
    // same stream positions whatever crossover_probability is.
    if (rng.bernoulli(config_.crossover_probability)) {
      uniform_crossover(a, b, config_.swap_probability, rng);
    }
    mutate(a, config_.mutation_probability, rng);
    mutate(b, config_.mutation_probability, rng);
    children.push_back(decoded_individual(std::move(a), state.space));
    if (children.size() < child_count) {
      children.push_back(decoded_individual(std::move(b), state.space));
    }
  }

  EvaluationCache new_entries;
  const BatchCounts counts = evaluate_through_cache(children, state.cache, new_entries);

  std::vector<Individual> next;
  next.reserve(pop_size);
  for (std::size_t k = 0; k < config_.elites; ++k) next.push_back(state.population[order[k]]);
  for (Individual& child : children) next.push_back(std::move(child));

  BestSoFar best = state.best;
  update_best(best, next, generation);

  StagnationState stagnation = state.stagnation;
  SearchSpace space = state.space;
  std::optional<Transition> transition;
  if (config_.stagnation.enabled) {
    StagnationMonitor monitor(config_.stagnation, state.stagnation);
    transition = monitor.update(generation, best.result.cost, best.x, config_.space);
    stagnation = monitor.state();
  }
  if (transition) {
    space = transition->space_after;
    // Re-encode into the new space; encode() clamps first. x and result stay: the genome is
    // only the handle for breeding, the evaluated real gains are what the elites keep.
    for (Individual& ind : next) ind.genome = encode(ind.x, space);
  }

  std::vector<double> next_costs(pop_size);
  for (std::size_t i = 0; i < pop_size; ++i) next_costs[i] = next[i].result.cost;
  const core::Summary summary = core::summarize(next_costs);
  GenerationRecord record{.generation = generation,
                          .best_cost = best.result.cost,
                          .best_x = best.x,
                          .pop_best = summary.min,
                          .pop_mean = summary.mean,
                          .pop_median = summary.median,
                          .pop_worst = summary.max,
                          .vss_state = stagnation.state,
                          .space = space,
                          .evaluations = counts.evaluations,
                          .cache_hits = counts.cache_hits,
                          .penalized = counts.penalized,
                          .wall_time_s = 0.0};

  // Commit. Reserve first so that no allocation can fail half-way through.
  state.history.reserve(state.history.size() + 1);
  state.transitions.reserve(state.transitions.size() + 1);
  state.cache.merge(new_entries);
  state.population = std::move(next);
  state.space = std::move(space);
  state.stagnation = stagnation;
  state.best = std::move(best);
  state.evaluations += counts.evaluations;
  state.cache_hits += counts.cache_hits;
  state.penalized += counts.penalized;
  if (transition) state.transitions.push_back(std::move(*transition));
  record.wall_time_s = seconds_since(start);
  state.history.push_back(std::move(record));
  state.next_generation = generation + 1;
  if (observer) observer(state.history.back());
}

GaState GeneticAlgorithm::run(const Observer& observer) const {
  GaState state = initialize(observer);
  resume(state, observer);
  return state;
}

void GeneticAlgorithm::resume(GaState& state, const Observer& observer) const {
  while (!finished(state)) step(state, observer);
}

}  // namespace vssga::ga
