#include "vssga/core/rng_streams.hpp"

#include <cassert>
#include <cmath>

namespace vssga::core {
namespace {

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

/// SplitMix64's output finaliser (a bijection on 64-bit words with full avalanche).
constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
  return (x << k) | (x >> (64 - k));
}

}  // namespace

Rng::Rng(std::uint64_t seed) noexcept {
  // SplitMix64 stream: consecutive outputs of a bijection of distinct counters, so the four
  // words are never all zero (the one state xoshiro must avoid).
  std::uint64_t counter = seed;
  for (auto& word : s_) {
    counter += kGolden;
    word = mix64(counter);
  }
}

std::uint64_t Rng::next_u64() noexcept {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform01() noexcept {
  // The top 53 bits are the best of xoshiro256**; scaling by 2^-53 is exact.
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

double Rng::uniform(double lo, double hi) noexcept {
  assert(std::isfinite(lo) && std::isfinite(hi) && lo <= hi);
  const double value = lo + (hi - lo) * uniform01();
  // lo + (hi - lo) * u can round up to hi for u just below 1; keep the half-open contract.
  return value < hi ? value : lo;
}

std::uint64_t Rng::uniform_index(std::uint64_t n) noexcept {
  assert(n >= 1);
  __extension__ using u128 = unsigned __int128;
  u128 product = static_cast<u128>(next_u64()) * n;
  auto low = static_cast<std::uint64_t>(product);
  if (low < n) {
    // Reject the 2^64 mod n low products that would over-represent some results.
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<u128>(next_u64()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

double Rng::standard_normal() noexcept {
  while (true) {
    const double u = 2 * uniform01() - 1;
    const double v = 2 * uniform01() - 1;
    const double s = u * u + v * v;
    if (s > 0 && s < 1) return u * std::sqrt(-2 * std::log(s) / s);
  }
}

bool Rng::bernoulli(double p) noexcept {
  return uniform01() < p;
}

Rng RngStreams::stream(std::uint64_t purpose, std::uint64_t generation,
                       std::uint64_t index) const noexcept {
  // Absorb one key word at a time through the bijective finaliser; distinct constants per
  // position keep (a, b) and (b, a) apart.
  std::uint64_t h = mix64(master_seed_ ^ kGolden);
  h = mix64(h ^ mix64(purpose + 0xA0761D6478BD642FULL));
  h = mix64(h ^ mix64(generation + 0xE7037ED1A0B428DBULL));
  h = mix64(h ^ mix64(index + 0x8EBC6AF09C88C6E3ULL));
  return Rng(h);
}

}  // namespace vssga::core
