#pragma once
/// The box the GA searches and its quantisation grid.

#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace vssga::ga {

/// A closed interval [lo, hi] of one decision variable.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;

  [[nodiscard]] double width() const noexcept { return hi - lo; }
  friend bool operator==(const Interval&, const Interval&) = default;
};

/// Per-gene interval and bit width. Gene i takes 2^bits_i grid values spread evenly over its
/// interval: code 0 -> lo, code 2^bits_i - 1 -> hi. Genes are laid out one after the other in
/// the chromosome (see genome.hpp); `offset(i)` is the first bit of gene i.
///
/// Invariant: a non-empty SearchSpace is valid (the constructor validates); the default one is
/// empty (dimension 0) and fails `validate()`. Immutable value type; thread-safe to share.
class SearchSpace {
 public:
  static constexpr int kMaxBits = 32;

  /// An empty space; a placeholder for configuration structs.
  SearchSpace() = default;

  /// Throws InputError when the sizes differ ("bits") or for any reason given in `validate()`.
  SearchSpace(std::vector<Interval> intervals, std::vector<int> bits);

  /// Throws InputError naming the first bad gene as "<prefix>genes[i].lo" / ".hi" / ".bits":
  /// non-finite bound, lo >= hi, infinite width, bits outside 1..32; or "<prefix>genes" when
  /// the space is empty.
  void validate(std::string_view prefix = {}) const;

  [[nodiscard]] std::size_t dimension() const noexcept { return intervals_.size(); }
  [[nodiscard]] const Interval& interval(std::size_t i) const { return intervals_.at(i); }
  [[nodiscard]] int bits(std::size_t i) const { return bits_.at(i); }
  [[nodiscard]] std::span<const Interval> intervals() const noexcept { return intervals_; }
  [[nodiscard]] std::span<const int> bits() const noexcept { return bits_; }
  /// First chromosome bit of gene i.
  [[nodiscard]] std::size_t offset(std::size_t i) const { return offsets_.at(i); }
  /// Chromosome length: the sum of all bit widths.
  [[nodiscard]] std::size_t total_bits() const noexcept { return total_bits_; }
  /// Largest code of gene i: 2^bits_i - 1.
  [[nodiscard]] std::uint64_t max_code(std::size_t i) const;
  /// Quantisation step of gene i: (hi - lo) / (2^bits_i - 1).
  [[nodiscard]] double step(std::size_t i) const;

  /// `value` clamped into gene i's interval. Precondition: value is not NaN.
  [[nodiscard]] double clamp(std::size_t i, double value) const;
  /// `x` clamped gene by gene. Throws std::invalid_argument on a size mismatch.
  [[nodiscard]] std::vector<double> clamp(std::span<const double> x) const;
  /// True when every x_i lies in its interval (and the size matches).
  [[nodiscard]] bool contains(std::span<const double> x) const noexcept;

  /// The space with interval i = [center_i - half_widths_i, center_i + half_widths_i]
  /// intersected with `original`'s interval i; bit widths are `original`'s.
  /// Throws InputError when sizes differ from `original.dimension()` or an intersection is
  /// empty or a single point (center outside the original, zero half-width).
  [[nodiscard]] static SearchSpace narrowed_around(std::span<const double> center,
                                                   std::span<const double> half_widths,
                                                   const SearchSpace& original);

  /// The space with interval i = [center_i - half_widths_i, center_i + half_widths_i]
  /// intersected with `hard_limits[i]` only (not with any original space): the publication's
  /// "Kp_i,best +/- 10000" (docs/METHOD.md section 6, "recentred"). Bit widths are `bits`'.
  /// Throws InputError when sizes differ from `bits.size()` or an intersection is empty or a
  /// single point (center outside its hard limit, zero half-width).
  [[nodiscard]] static SearchSpace recentred_around(std::span<const double> center,
                                                    std::span<const double> half_widths,
                                                    std::span<const Interval> hard_limits,
                                                    std::span<const int> bits);

  /// Genes of `x` outside this space's intervals (0 when x lies inside; x.size() must equal
  /// dimension(), else std::invalid_argument).
  [[nodiscard]] std::size_t count_outside(std::span<const double> x) const;

  friend bool operator==(const SearchSpace&, const SearchSpace&) = default;

 private:
  std::vector<Interval> intervals_;
  std::vector<int> bits_;
  std::vector<std::size_t> offsets_;
  std::size_t total_bits_ = 0;
};

}  // namespace vssga::ga

/// Prints "[lo, hi]".
template <>
struct fmt::formatter<vssga::ga::Interval> {
  constexpr auto parse(fmt::format_parse_context& ctx) { return ctx.begin(); }
  fmt::format_context::iterator format(const vssga::ga::Interval& interval,
                                       fmt::format_context& ctx) const;
};

/// Prints "{[lo, hi]/bits, ...}", e.g. "{[50, 220]/8, [1000, 35000]/16}"; numbers in their
/// shortest round-trip form.
template <>
struct fmt::formatter<vssga::ga::SearchSpace> {
  constexpr auto parse(fmt::format_parse_context& ctx) { return ctx.begin(); }
  fmt::format_context::iterator format(const vssga::ga::SearchSpace& space,
                                       fmt::format_context& ctx) const;
};
