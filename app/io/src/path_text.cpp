#include "vssga/app/io/path_text.hpp"

#include <fmt/format.h>

namespace vssga::app {

std::string quoted_path(std::string_view path) {
  constexpr std::size_t kLongest = 160, kHead = 100, kTail = 40;
  if (path.size() <= kLongest) return fmt::format("\"{}\"", path);
  return fmt::format("\"{}...({} bytes)...{}\"", path.substr(0, kHead), path.size(),
                     path.substr(path.size() - kTail));
}

}  // namespace vssga::app
