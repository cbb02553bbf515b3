#pragma once
/// Real values <-> chromosome, through a SearchSpace's grid.
///
/// Gene i's code c in [0, 2^bits_i - 1] stands for lo_i + c * step_i, except that the top code
/// stands for hi_i exactly. Encoding clamps into [lo_i, hi_i] and picks the nearest grid value
/// (ties to the lower code), so:
/// - decode(encode(v)) == v bit for bit when v is a grid value;
/// - |decode(encode(x)) - clamp(x)| <= step/2 (up to the rounding of the grid values).

#include <cstdint>
#include <span>
#include <vector>

#include "vssga/ga/genome.hpp"
#include "vssga/ga/search_space.hpp"

namespace vssga::ga {

/// The grid value of code `code` of gene `gene`. Precondition: code <= max_code (asserted).
[[nodiscard]] double decode_gene(std::uint64_t code, std::size_t gene, const SearchSpace& space);

/// The code of the grid value nearest to clamp(value). Throws std::invalid_argument for NaN.
[[nodiscard]] std::uint64_t encode_gene(double value, std::size_t gene, const SearchSpace& space);

/// The genome (size space.total_bits()) of `x` (size space.dimension()).
/// Throws std::invalid_argument on a size mismatch or a NaN value.
[[nodiscard]] Genome encode(std::span<const double> x, const SearchSpace& space);

/// Writes the real values of `genome` into `out` (size space.dimension()).
/// Throws std::invalid_argument when genome.size() != space.total_bits() or out has the wrong
/// size.
void decode(const Genome& genome, const SearchSpace& space, std::span<double> out);

/// Convenience: decode into a new vector.
[[nodiscard]] std::vector<double> decode(const Genome& genome, const SearchSpace& space);

}  // namespace vssga::ga
