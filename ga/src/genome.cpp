#include "vssga/ga/genome.hpp"

#include <fmt/format.h>

#include <bit>
#include <cassert>

#include "vssga/core/error.hpp"

namespace vssga::ga {
namespace {

constexpr std::size_t kWordBits = 64;

constexpr std::uint64_t mask_of(std::size_t pos) noexcept {
  return std::uint64_t{1} << (pos % kWordBits);
}

}  // namespace

Genome::Genome(std::size_t size) : words_((size + kWordBits - 1) / kWordBits, 0), size_(size) {}

Genome Genome::from_string(std::string_view bits) {
  Genome genome(bits.size());
  for (std::size_t pos = 0; pos < bits.size(); ++pos) {
    if (bits[pos] != '0' && bits[pos] != '1') {
      throw core::InputError("genome", "only '0' and '1'",
                             fmt::format("'{}' at position {}", bits[pos], pos));
    }
    genome.set(pos, bits[pos] == '1');
  }
  return genome;
}

std::string Genome::to_string() const {
  std::string out(size_, '0');
  for (std::size_t pos = 0; pos < size_; ++pos) {
    if (get(pos)) out[pos] = '1';
  }
  return out;
}

bool Genome::get(std::size_t pos) const noexcept {
  assert(pos < size_);
  return (words_[pos / kWordBits] & mask_of(pos)) != 0;
}

void Genome::set(std::size_t pos, bool value) noexcept {
  assert(pos < size_);
  if (value) {
    words_[pos / kWordBits] |= mask_of(pos);
  } else {
    words_[pos / kWordBits] &= ~mask_of(pos);
  }
}

void Genome::flip(std::size_t pos) noexcept {
  assert(pos < size_);
  words_[pos / kWordBits] ^= mask_of(pos);
}

std::size_t Genome::count() const noexcept {
  std::size_t ones = 0;
  for (const std::uint64_t w : words_) ones += static_cast<std::size_t>(std::popcount(w));
  return ones;
}

std::uint64_t Genome::read_unsigned(std::size_t pos, int width) const noexcept {
  assert(width >= 1 && width <= 64 && pos + static_cast<std::size_t>(width) <= size_);
  // Bit by bit: genes are at most 32 bits and decoding is far from the hot path (the
  // evaluation is), so clarity of the MSB-first layout wins over word tricks.
  std::uint64_t value = 0;
  for (int k = 0; k < width; ++k)
    value = (value << 1) | (get(pos + static_cast<std::size_t>(k)) ? 1U : 0U);
  return value;
}

void Genome::write_unsigned(std::size_t pos, int width, std::uint64_t value) noexcept {
  assert(width >= 1 && width <= 64 && pos + static_cast<std::size_t>(width) <= size_);
  assert(width == 64 || value < (std::uint64_t{1} << width));
  for (int k = 0; k < width; ++k) {
    set(pos + static_cast<std::size_t>(k), ((value >> (width - 1 - k)) & 1U) != 0);
  }
}

}  // namespace vssga::ga
