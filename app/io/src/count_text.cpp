#include "vssga/app/io/count_text.hpp"

#include <fmt/format.h>

namespace vssga::app {

std::string count_of(std::size_t n, std::string_view noun) {
  return fmt::format("{} {}{}", n, noun, n == 1 ? "" : "s");
}

}  // namespace vssga::app
