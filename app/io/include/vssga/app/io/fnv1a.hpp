#pragma once
/// FNV-1a 64, the hash that names a configuration (config_hash) and checks a checkpoint: tiny,
/// stable across platforms and versions, and not a security measure (nothing here needs one).

#include <cstdint>
#include <string>
#include <string_view>

namespace vssga::app {

/// The hash of nothing, FNV-1a's offset basis.
inline constexpr std::uint64_t kFnv1a64Start = 0xcbf29ce484222325ull;

/// The hash of `bytes`; with `hash` the hash of earlier bytes, that of both in a row (so a long
/// sequence can be hashed piece by piece).
[[nodiscard]] constexpr std::uint64_t fnv1a_64(std::string_view bytes,
                                               std::uint64_t hash = kFnv1a64Start) noexcept {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

/// fnv1a_64 as 16 lower-case hex digits.
[[nodiscard]] std::string fnv1a_64_hex(std::string_view bytes);

}  // namespace vssga::app
