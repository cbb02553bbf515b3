#pragma once
/// Everything a GA run is made of, as plain values: a checkpoint is a copy of `GaState`.
///
/// Resuming is exact: `GeneticAlgorithm::step` reads nothing but its configuration and a
/// `GaState`, and every random draw comes from a stream keyed by (purpose, generation, index)
/// under the configured seed, so no engine position has to be saved. A serialised and
/// restored GaState (bit-exact doubles) continues bit for bit like the uninterrupted run.

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "vssga/core/evaluation_problem.hpp"
#include "vssga/ga/genome.hpp"
#include "vssga/ga/search_space.hpp"
#include "vssga/ga/stagnation_monitor.hpp"

namespace vssga::ga {

/// One member of a population.
struct Individual {
  /// The chromosome in the current search space; what crossover and mutation act on.
  Genome genome;
  /// The real point that was evaluated. Usually decode(genome); but individual 0 of
  /// generation 0 and every individual across a change of space keep their exact values
  /// (the genome is re-encoded, x is not), so elites keep their exact real gains.
  std::vector<double> x;
  /// The evaluation of x.
  core::EvaluationResult result;

  friend bool operator==(const Individual&, const Individual&) = default;
};

/// Summary of one generation, as reported to the observer and kept in the history.
struct GenerationRecord {
  int generation = 0;
  /// Best-so-far cost and point after this generation (over the whole run).
  double best_cost = 0.0;
  std::vector<double> best_x;
  /// Cost statistics of this generation's population (median: mean of the two middle values
  /// for an even population).
  double pop_best = 0.0;
  double pop_mean = 0.0;
  double pop_median = 0.0;
  double pop_worst = 0.0;
  /// VSS state and space after this generation's monitor update (what the next generation is
  /// bred in); a transition at this generation is already applied.
  VssState vss_state = VssState::Normal;
  SearchSpace space;
  /// Problem evaluations run in this generation, individuals served from the cache (earlier
  /// generations or a duplicate within this one), and evaluations of this generation that
  /// returned a penalized result. Elites are copied, neither evaluated nor counted.
  std::size_t evaluations = 0;
  std::size_t cache_hits = 0;
  std::size_t penalized = 0;
  /// Wall-clock seconds of this generation. The only non-deterministic field.
  double wall_time_s = 0.0;

  friend bool operator==(const GenerationRecord&, const GenerationRecord&) = default;
};

/// The best point found so far, kept as real numbers independent of any encoding.
struct BestSoFar {
  std::vector<double> x;
  core::EvaluationResult result;
  /// The generation that first produced it (a later equal cost does not replace it).
  int generation = 0;

  friend bool operator==(const BestSoFar&, const BestSoFar&) = default;
};

/// Cache key of a point: the bit patterns of its values (std::bit_cast), so equal keys mean
/// bit-identical points, and std::map orders them deterministically for serialisation.
using CacheKey = std::vector<std::uint64_t>;
using EvaluationCache = std::map<CacheKey, core::EvaluationResult>;

/// The key of `x`.
[[nodiscard]] CacheKey cache_key(std::span<const double> x);
/// The point of a key (inverse of cache_key).
[[nodiscard]] std::vector<double> point_of(const CacheKey& key);

/// The complete state of a run between two generations.
struct GaState {
  /// Generation the next `step` breeds (1 after initialize()).
  int next_generation = 0;
  /// Current population; after initialize() and every step, of size GaConfig::population.
  std::vector<Individual> population;
  /// Current search space (the original one, or a narrowed one).
  SearchSpace space;
  /// Stagnation monitor state.
  StagnationState stagnation;
  BestSoFar best;
  /// Every point evaluated so far and its result.
  EvaluationCache cache;
  /// Cumulative counts: sums of the GenerationRecord fields of the same names.
  std::size_t evaluations = 0;
  std::size_t cache_hits = 0;
  std::size_t penalized = 0;
  /// One record per generation run so far, generation 0 first.
  std::vector<GenerationRecord> history;
  /// Every change of search space, in order.
  std::vector<Transition> transitions;

  friend bool operator==(const GaState&, const GaState&) = default;
};

}  // namespace vssga::ga
