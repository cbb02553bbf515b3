#include "vssga/ga/encoding.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace vssga::ga {

double decode_gene(std::uint64_t code, std::size_t gene, const SearchSpace& space) {
  const std::uint64_t top = space.max_code(gene);
  assert(code <= top);
  const Interval& in = space.interval(gene);
  // The top code is hi exactly (lo + top * step may miss it by an ulp), so the bounds are
  // always representable, as the method requires (2^bits - 1 -> hi).
  if (code == top) return in.hi;
  return in.lo + static_cast<double>(code) * space.step(gene);
}

std::uint64_t encode_gene(double value, std::size_t gene, const SearchSpace& space) {
  if (std::isnan(value)) {
    throw std::invalid_argument(fmt::format("encode: gene {} is NaN", gene));
  }
  const double v = space.clamp(gene, value);
  const Interval& in = space.interval(gene);
  const std::uint64_t top = space.max_code(gene);
  const double t = (v - in.lo) / space.step(gene);
  auto code =
      static_cast<std::uint64_t>(std::clamp(std::floor(t + 0.5), 0.0, static_cast<double>(top)));
  // The division above can be off by an ulp; comparing the neighbours' grid values makes the
  // result the exact nearest code, hence decode(encode(grid value)) == grid value bit for bit.
  const auto distance = [&](std::uint64_t c) { return std::fabs(decode_gene(c, gene, space) - v); };
  if (code > 0 && distance(code - 1) <= distance(code)) --code;
  if (code < top && distance(code + 1) < distance(code)) ++code;
  return code;
}

Genome encode(std::span<const double> x, const SearchSpace& space) {
  if (x.size() != space.dimension()) {
    throw std::invalid_argument(
        fmt::format("encode: expected {} values, found {}", space.dimension(), x.size()));
  }
  Genome genome(space.total_bits());
  for (std::size_t i = 0; i < x.size(); ++i) {
    genome.write_unsigned(space.offset(i), space.bits(i), encode_gene(x[i], i, space));
  }
  return genome;
}

void decode(const Genome& genome, const SearchSpace& space, std::span<double> out) {
  if (genome.size() != space.total_bits() || out.size() != space.dimension()) {
    throw std::invalid_argument(
        fmt::format("decode: expected a {}-bit genome and {} outputs, found {} bits and {} outputs",
                    space.total_bits(), space.dimension(), genome.size(), out.size()));
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = decode_gene(genome.read_unsigned(space.offset(i), space.bits(i)), i, space);
  }
}

std::vector<double> decode(const Genome& genome, const SearchSpace& space) {
  std::vector<double> out(space.dimension());
  decode(genome, space, out);
  return out;
}

}  // namespace vssga::ga
