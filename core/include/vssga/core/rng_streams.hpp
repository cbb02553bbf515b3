#pragma once
/// Deterministic, platform-independent random numbers keyed by purpose.
///
/// Every random draw of a run comes from an engine obtained as
/// `RngStreams(master_seed).stream(purpose, generation, index)`. The engine depends only on those
/// four integers, never on which thread asks or in which order, so a run is reproducible for any
/// thread count and can be resumed at any generation without saving engine positions.
///
/// The distributions are written here (not taken from <random>), because the standard
/// library's distributions are allowed to differ between implementations.

#include <cstdint>

namespace vssga::core {

/// xoshiro256** (Blackman & Vigna), seeded by SplitMix64. Small (32 bytes), fast, and with a
/// period of 2^256 - 1; the streams handed out by `RngStreams` are far shorter than that, so
/// overlap between two streams is negligible.
///
/// Thread-safety: an `Rng` is a value; use one per thread (copies continue identically).
class Rng {
 public:
  /// Seeds the four state words from `seed` with SplitMix64 (any seed is fine, 0 included).
  explicit Rng(std::uint64_t seed) noexcept;

  /// The next 64 uniformly distributed bits.
  std::uint64_t next_u64() noexcept;

  /// Uniform on [0, 1) with 53 random bits (every multiple of 2^-53 equally likely).
  double uniform01() noexcept;

  /// Uniform on [lo, hi) for lo < hi; returns lo when lo == hi.
  /// Precondition: lo <= hi, both finite (asserted).
  double uniform(double lo, double hi) noexcept;

  /// Uniform integer in [0, n), exactly unbiased (Lemire's multiply-shift with rejection).
  /// Precondition: n >= 1 (asserted). Consumes one draw, rarely more.
  std::uint64_t uniform_index(std::uint64_t n) noexcept;

  /// True with probability p (p <= 0: never, p >= 1: always). Always consumes exactly one draw,
  /// so the position of later draws does not depend on p.
  bool bernoulli(double p) noexcept;

  /// A standard normal variate (mean 0, variance 1): Marsaglia's polar method on pairs of
  /// uniform draws, rejecting pairs outside the unit disc (consumes 2 draws, 2.55 on average).
  /// Uses std::log and std::sqrt: the same bits for the same binary and C library.
  double standard_normal() noexcept;

  friend bool operator==(const Rng&, const Rng&) = default;

 private:
  std::uint64_t s_[4];
};

/// Hands out independent engines keyed by (purpose, generation, index) under one master seed.
///
/// The key is mixed with a bijective 64-bit finaliser per word, so any change of any key word
/// gives an unrelated engine. Callers own the meaning of `purpose` (e.g. the GA reserves a few
/// small constants); `generation` and `index` are free for the caller to use.
/// Thread-safety: immutable; `stream()` may be called concurrently.
class RngStreams {
 public:
  explicit RngStreams(std::uint64_t master_seed) noexcept : master_seed_(master_seed) {}

  /// The engine for this key; the same key always gives the same sequence.
  [[nodiscard]] Rng stream(std::uint64_t purpose, std::uint64_t generation,
                           std::uint64_t index) const noexcept;

  [[nodiscard]] std::uint64_t master_seed() const noexcept { return master_seed_; }

 private:
  std::uint64_t master_seed_;
};

}  // namespace vssga::core
