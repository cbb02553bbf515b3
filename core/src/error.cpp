#include "vssga/core/error.hpp"

#include <fmt/format.h>

namespace vssga::core {

InputError::InputError(std::string_view field, std::string_view expected, std::string_view found)
    : std::runtime_error(fmt::format("{}: expected {}, found {}", field, expected, found)),
      field_(field) {}

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

std::string format_number(double value) { return fmt::format("{}", value); }

}  // namespace vssga::core
