#include "vssga/ga/ga_state.hpp"

#include <bit>

namespace vssga::ga {

CacheKey cache_key(std::span<const double> x) {
  CacheKey key(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) key[i] = std::bit_cast<std::uint64_t>(x[i]);
  return key;
}

std::vector<double> point_of(const CacheKey& key) {
  std::vector<double> x(key.size());
  for (std::size_t i = 0; i < key.size(); ++i) x[i] = std::bit_cast<double>(key[i]);
  return x;
}

}  // namespace vssga::ga
