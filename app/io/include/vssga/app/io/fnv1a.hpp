#pragma once
/// FNV-1a 64, the hash that names a configuration (config_hash) and checks a checkpoint: tiny,
/// stable across platforms and versions, and not a security measure (nothing here needs one).

#include <cstdint>
#include <string>
#include <string_view>

namespace vssga::app {

[[nodiscard]] constexpr std::uint64_t fnv1a_64(std::string_view bytes) noexcept {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

/// fnv1a_64 as 16 lower-case hex digits.
[[nodiscard]] std::string fnv1a_64_hex(std::string_view bytes);

}  // namespace vssga::app
