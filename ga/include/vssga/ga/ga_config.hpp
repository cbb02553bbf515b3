#pragma once
/// Settings of one GA run. Defaults are the publication's Table 1 (docs/METHOD.md section 6); the
/// problem-specific parts (space, initial box, narrowing half-widths) have no default here,
/// because the GA knows nothing of robots: the app fills them.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "vssga/ga/search_space.hpp"
#include "vssga/ga/stagnation_monitor.hpp"

namespace vssga::ga {

struct GaConfig {
  static constexpr std::size_t kMaxPopulation = 1'000'000;
  static constexpr int kMaxGenerations = 10'000'000;

  /// Individuals per generation.
  std::size_t population = 100;
  /// Best individuals copied unchanged into the next generation.
  std::size_t elites = 6;
  /// Entrants per tournament (drawn with replacement).
  std::size_t tournament_size = 2;
  /// Probability that a pair of parents undergoes uniform crossover.
  double crossover_probability = 0.875;
  /// Per-bit swap probability of uniform crossover.
  double swap_probability = 0.5;
  /// Per-bit flip probability of mutation.
  double mutation_probability = 0.01;
  /// Generations bred after the initial population (generation 0): a run evaluates
  /// generations 0..generations.
  int generations = 200;
  /// Master seed of every random stream of the run.
  std::uint64_t seed = 1;
  /// The original search space (genes, bounds, bits).
  SearchSpace space;
  /// The manually tuned point: individual 0 of generation 0, and the centre of the initial box.
  std::vector<double> initial_center;
  /// Half-widths of the initial box around `initial_center` (>= 0; 0 pins a gene).
  std::vector<double> initial_half_widths;
  /// Variable-search-space settings.
  StagnationConfig stagnation;

  /// Range-checks every field; throws InputError naming "<prefix><field>", the allowed range and
  /// the value found. Nested fields read "<prefix>space.genes[i].lo",
  /// "<prefix>stagnation.half_widths[i]", ...
  void validate(std::string_view prefix = {}) const;
};

}  // namespace vssga::ga
