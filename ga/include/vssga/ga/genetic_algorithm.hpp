#pragma once
/// The variable-search-space GA of docs/METHOD.md section 6 (minimisation).
///
/// Generation 0: individual 0 is `initial_center` exactly; individual i >= 1 is drawn uniformly
/// in the box initial_center +/- initial_half_widths (stream (kInit, 0, i), one draw per gene),
/// clipped to the space and snapped to its grid.
/// Generation g >= 1: rank the population by (cost, index); copy the `elites` best unchanged;
/// breed the rest in pairs, pair p drawing from stream (kBreed, g, p): two tournaments, copy
/// the parents' genomes, uniform crossover with `crossover_probability`, mutate both; the last
/// pair may give one child. Children are decoded in the current space and evaluated in one
/// batch, new points only (first occurrence order); repeats come from the cache. The best-so-
/// far changes only on a strictly lower cost. Then the stagnation monitor may change the space;
/// the whole population is then re-encoded into the new space (x and results are kept).
///
/// Determinism: every number in GaState and GenerationRecord except wall_time_s is a function
/// of the configuration and the problem only, not of the thread count.

#include <cstdint>
#include <functional>

#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/evaluation_problem.hpp"
#include "vssga/core/rng_streams.hpp"
#include "vssga/ga/ga_config.hpp"
#include "vssga/ga/ga_state.hpp"

namespace vssga::ga {

/// Stream purposes the GA draws from (core::RngStreams). Other users of the same master seed
/// should use purposes >= 1000.
namespace rng_purpose {
/// Initial population: stream (kInit, 0, individual).
inline constexpr std::uint64_t kInit = 1;
/// Breeding: stream (kBreed, generation, pair).
inline constexpr std::uint64_t kBreed = 2;
}  // namespace rng_purpose

class GeneticAlgorithm {
 public:
  /// Called once per generation (generation 0 included) after the state is updated.
  using Observer = std::function<void(const GenerationRecord&)>;

  /// Validates `config` (InputError, see GaConfig::validate), checks that `evaluator` evaluates
  /// `problem` (std::invalid_argument) and that the problem has the space's dimension
  /// (InputError "space"). Keeps a reference to `evaluator`, which must outlive the GA.
  GeneticAlgorithm(GaConfig config, const core::EvaluationProblem& problem,
                   core::BatchEvaluator& evaluator);

  /// Builds and evaluates generation 0; returns a state with next_generation == 1.
  /// Throws core::BatchEvaluationError if an evaluation fails.
  [[nodiscard]] GaState initialize(const Observer& observer = {}) const;

  /// Runs generation state.next_generation. Strong guarantee: if an evaluation throws
  /// (core::BatchEvaluationError), `state` is unchanged and the step may be retried.
  /// Throws std::logic_error when finished(state), std::invalid_argument when `state` does not
  /// fit this configuration (population size, genome length, dimension).
  void step(GaState& state, const Observer& observer = {}) const;

  /// True once generation `config.generations` has run.
  [[nodiscard]] bool finished(const GaState& state) const noexcept;

  /// initialize() then step() until finished.
  [[nodiscard]] GaState run(const Observer& observer = {}) const;
  /// Continues a (restored) state until finished.
  void resume(GaState& state, const Observer& observer = {}) const;

  [[nodiscard]] const GaConfig& config() const noexcept { return config_; }

  /// Checks that `state` (e.g. restored from a file) fits this configuration before step()
  /// touches it: initialised, population size, space layout, genome lengths, dimensions, and
  /// every cost finite. Throws std::invalid_argument naming what does not fit.
  void check_compatible(const GaState& state) const;

 private:
  struct BatchCounts;
  BatchCounts evaluate_through_cache(std::vector<Individual>& individuals,
                                     const EvaluationCache& cache,
                                     EvaluationCache& new_entries) const;

  GaConfig config_;
  core::BatchEvaluator* evaluator_;
  core::RngStreams streams_;
};

}  // namespace vssga::ga
