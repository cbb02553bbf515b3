#pragma once
/// The GA's chromosome: a fixed-length bit string.
///
/// Layout. Bit positions run 0 .. size()-1 and read left to right in `to_string()`. Gene i of a
/// `SearchSpace` occupies positions [offset_i, offset_i + bits_i), most significant bit first:
/// position offset_i holds bit (bits_i - 1) of the gene's unsigned code and position
/// offset_i + bits_i - 1 its least significant bit. With the gains layout (six 8-bit Kv then six
/// 16-bit Kp genes) Kv_1 is positions 0..7, Kp_1 positions 48..63, 144 bits in all.
///
/// Storage: position p lives in words()[p / 64], bit (p % 64) (LSB = lowest position). The bits
/// of the last word beyond size() are always zero, so equal genomes have equal words.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vssga::ga {

class Genome {
 public:
  /// An empty genome (size 0).
  Genome() = default;
  /// `size` bits, all zero.
  explicit Genome(std::size_t size);

  /// Parses a string of '0' and '1' (position 0 first), as written by `to_string()`.
  /// Throws InputError ("genome") on any other character.
  [[nodiscard]] static Genome from_string(std::string_view bits);
  /// '0'/'1' per position, position 0 first; handy for checkpoints and test messages.
  [[nodiscard]] std::string to_string() const;

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  /// Precondition for get/set/flip: pos < size() (asserted).
  [[nodiscard]] bool get(std::size_t pos) const noexcept;
  void set(std::size_t pos, bool value) noexcept;
  void flip(std::size_t pos) noexcept;
  /// Number of one bits.
  [[nodiscard]] std::size_t count() const noexcept;

  /// The `width` bits at [pos, pos + width) as an unsigned number, position pos being the most
  /// significant. Precondition: 1 <= width <= 64, pos + width <= size() (asserted).
  [[nodiscard]] std::uint64_t read_unsigned(std::size_t pos, int width) const noexcept;
  /// Writes the low `width` bits of `value` to [pos, pos + width), most significant first.
  /// Same preconditions as `read_unsigned`; value < 2^width (asserted).
  void write_unsigned(std::size_t pos, int width, std::uint64_t value) noexcept;

  [[nodiscard]] std::span<const std::uint64_t> words() const noexcept { return words_; }

  friend bool operator==(const Genome&, const Genome&) = default;

 private:
  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

}  // namespace vssga::ga
