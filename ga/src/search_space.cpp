#include "vssga/ga/search_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "vssga/core/error.hpp"

namespace vssga::ga {

using core::format_number;
using core::InputError;

SearchSpace::SearchSpace(std::vector<Interval> intervals, std::vector<int> bits)
    : intervals_(std::move(intervals)), bits_(std::move(bits)) {
  if (bits_.size() != intervals_.size()) {
    throw InputError("bits", fmt::format("{} entries (one per interval)", intervals_.size()),
                     fmt::format("{}", bits_.size()));
  }
  validate();
  offsets_.reserve(bits_.size());
  for (const int b : bits_) {
    offsets_.push_back(total_bits_);
    total_bits_ += static_cast<std::size_t>(b);
  }
}

void SearchSpace::validate(std::string_view prefix) const {
  if (intervals_.empty()) {
    throw InputError(fmt::format("{}genes", prefix), "at least one gene", "none");
  }
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const auto [lo, hi] = intervals_[i];
    const auto field = [&](std::string_view member) {
      return fmt::format("{}genes[{}].{}", prefix, i, member);
    };
    if (!std::isfinite(lo)) throw InputError(field("lo"), "a finite number", format_number(lo));
    if (!std::isfinite(hi)) throw InputError(field("hi"), "a finite number", format_number(hi));
    if (!(lo < hi)) {
      throw InputError(field("hi"), fmt::format("a value greater than lo = {}", lo),
                       format_number(hi));
    }
    if (!std::isfinite(hi - lo)) {
      throw InputError(field("hi"), "a finite width hi - lo", format_number(hi - lo));
    }
    if (bits_[i] < 1 || bits_[i] > kMaxBits) {
      throw InputError(field("bits"), fmt::format("1 to {}", kMaxBits),
                       fmt::format("{}", bits_[i]));
    }
  }
}

std::uint64_t SearchSpace::max_code(std::size_t i) const {
  return (std::uint64_t{1} << bits(i)) - 1;
}

double SearchSpace::step(std::size_t i) const {
  return interval(i).width() / static_cast<double>(max_code(i));
}

double SearchSpace::clamp(std::size_t i, double value) const {
  const Interval& in = interval(i);
  return std::clamp(value, in.lo, in.hi);
}

std::vector<double> SearchSpace::clamp(std::span<const double> x) const {
  if (x.size() != dimension()) {
    throw std::invalid_argument(
        fmt::format("SearchSpace::clamp: expected {} values, found {}", dimension(), x.size()));
  }
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = clamp(i, x[i]);
  return out;
}

bool SearchSpace::contains(std::span<const double> x) const noexcept {
  if (x.size() != dimension()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(intervals_[i].lo <= x[i] && x[i] <= intervals_[i].hi)) return false;
  }
  return true;
}

SearchSpace SearchSpace::narrowed_around(std::span<const double> center,
                                         std::span<const double> half_widths,
                                         const SearchSpace& original) {
  const std::size_t n = original.dimension();
  if (center.size() != n) {
    throw InputError("center", fmt::format("{} values", n), fmt::format("{}", center.size()));
  }
  if (half_widths.size() != n) {
    throw InputError("half_widths", fmt::format("{} values", n),
                     fmt::format("{}", half_widths.size()));
  }
  std::vector<Interval> narrowed(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Interval& in = original.intervals_[i];
    narrowed[i] = Interval{std::max(in.lo, center[i] - half_widths[i]),
                           std::min(in.hi, center[i] + half_widths[i])};
    if (!(narrowed[i].lo < narrowed[i].hi)) {
      throw InputError(fmt::format("center[{}]", i),
                       fmt::format("a value whose interval +/- {} overlaps [{}, {}]",
                                   half_widths[i], in.lo, in.hi),
                       format_number(center[i]));
    }
  }
  return SearchSpace(std::move(narrowed), original.bits_);
}

SearchSpace SearchSpace::recentred_around(std::span<const double> center,
                                          std::span<const double> half_widths,
                                          std::span<const Interval> hard_limits,
                                          std::span<const int> bits) {
  const std::size_t n = bits.size();
  if (center.size() != n) {
    throw InputError("center", fmt::format("{} values", n), fmt::format("{}", center.size()));
  }
  if (half_widths.size() != n) {
    throw InputError("half_widths", fmt::format("{} values", n),
                     fmt::format("{}", half_widths.size()));
  }
  if (hard_limits.size() != n) {
    throw InputError("hard_limits", fmt::format("{} intervals", n),
                     fmt::format("{}", hard_limits.size()));
  }
  std::vector<Interval> recentred(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Interval& limit = hard_limits[i];
    recentred[i] = Interval{std::max(limit.lo, center[i] - half_widths[i]),
                            std::min(limit.hi, center[i] + half_widths[i])};
    if (!(recentred[i].lo < recentred[i].hi)) {
      throw InputError(
          fmt::format("center[{}]", i),
          fmt::format("a value whose interval +/- {} overlaps the hard limits [{}, {}]",
                      half_widths[i], limit.lo, limit.hi),
          format_number(center[i]));
    }
  }
  return SearchSpace(std::move(recentred), std::vector<int>(bits.begin(), bits.end()));
}

std::size_t SearchSpace::count_outside(std::span<const double> x) const {
  if (x.size() != dimension()) {
    throw std::invalid_argument(fmt::format(
        "SearchSpace::count_outside: expected {} values, found {}", dimension(), x.size()));
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(intervals_[i].lo <= x[i] && x[i] <= intervals_[i].hi)) ++n;
  }
  return n;
}

}  // namespace vssga::ga

fmt::format_context::iterator fmt::formatter<vssga::ga::Interval>::format(
    const vssga::ga::Interval& interval, fmt::format_context& ctx) const {
  return fmt::format_to(ctx.out(), "[{}, {}]", interval.lo, interval.hi);
}

fmt::format_context::iterator fmt::formatter<vssga::ga::SearchSpace>::format(
    const vssga::ga::SearchSpace& space, fmt::format_context& ctx) const {
  auto out = fmt::format_to(ctx.out(), "{{");
  for (std::size_t i = 0; i < space.dimension(); ++i) {
    out = fmt::format_to(out, "{}{}/{}", i == 0 ? "" : ", ", space.interval(i), space.bits(i));
  }
  return fmt::format_to(out, "}}");
}
