#pragma once
/// The GA's variation and selection operators. Each takes the engine explicitly, so the caller
/// decides which stream (purpose, generation, index) a draw comes from.

#include <cstddef>
#include <span>

#include "vssga/core/rng_streams.hpp"
#include "vssga/ga/genome.hpp"

namespace vssga::ga {

/// Tournament selection for minimisation: draws `size` entrants uniformly with replacement and
/// returns the index of the one with the lowest cost (ties: the lower index).
/// Consumes exactly `size` index draws. Throws std::invalid_argument when costs is empty or
/// size < 1. Precondition: no NaN cost.
[[nodiscard]] std::size_t tournament_select(std::span<const double> costs, std::size_t size,
                                            core::Rng& rng);

/// Uniform crossover: for every position, swaps a's and b's bits with probability
/// `swap_probability`. Consumes one draw per position. Throws std::invalid_argument when the
/// sizes differ.
void uniform_crossover(Genome& a, Genome& b, double swap_probability, core::Rng& rng);

/// Flips every bit independently with probability `flip_probability`. Consumes one draw per
/// position.
void mutate(Genome& genome, double flip_probability, core::Rng& rng);

}  // namespace vssga::ga
