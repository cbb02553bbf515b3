#include "vssga/app/io/fnv1a.hpp"

#include <fmt/format.h>

namespace vssga::app {

std::string fnv1a_64_hex(std::string_view bytes) {
  return fmt::format("{:016x}", fnv1a_64(bytes));
}

}  // namespace vssga::app
