#include "vssga/app/io/integer_range.hpp"

#include <fmt/format.h>

#include "vssga/core/error.hpp"

namespace vssga::app {

void IntegerRange::check(std::int64_t value, std::string_view field) const {
  if (!contains(value)) {
    throw core::InputError(field, fmt::format("an integer in {}..{}", lo, hi),
                           fmt::format("{}", value));
  }
}

}  // namespace vssga::app
