#include "vssga/app/cli/option_checks.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <limits>

#include "vssga/app/io/numbers.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

/// The range of an integer option that has none of its own: every such option is an int.
constexpr IntegerRange kIntRange{std::numeric_limits<int>::min(), std::numeric_limits<int>::max()};
constexpr IntegerRange kUnsignedIntRange{0, std::numeric_limits<int>::max()};

/// The refusal of an empty value, as main's check of every option words it: an empty value is
/// a mistake (a variable that expanded to nothing), not a number.
constexpr const char* kEmpty = "expected a value, found an empty string";

CLI::Validator named(CLI::Validator validator) {
  validator.name(kNumberCheckName);
  return validator;
}

bool has_number_check(CLI::Option& option) {
  try {
    (void)option.get_validator(kNumberCheckName);
    return true;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

}  // namespace

CLI::Validator in_range(IntegerRange range) {
  return named(CLI::Validator(
      [range](std::string& text) {
        if (text.empty()) return std::string(kEmpty);
        const IntegerText integer = read_integer(text);
        if (integer.kind == IntegerText::Kind::Integer && range.contains(integer.value)) {
          text = fmt::format("{}", integer.value);
          return std::string();
        }
        return fmt::format("expected an integer in {}..{}, found {}", range.lo, range.hi, text);
      },
      fmt::format("{}..{}", range.lo, range.hi)));
}

CLI::Validator number_in(double lo, double hi, const std::string& what) {
  return named(CLI::Validator(
      [lo, hi, what](std::string& text) {
        if (text.empty()) return std::string(kEmpty);
        const NumberText number = read_number(text);
        if (number.kind == NumberText::Kind::Finite && number.value >= lo && number.value <= hi) {
          text = core::format_number(number.value);
          return std::string();
        }
        return fmt::format("expected {} in {}..{}, found {}", what, core::format_number(lo),
                           core::format_number(hi), text);
      },
      ""));
}

void check_every_number(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_size_max() == 0 || has_number_check(*option)) continue;
    // The type CLI11 derived from the variable ("INT", "UINT", "FLOAT"), before any check's
    // description is appended to it.
    const std::string type = option->get_type_name();
    const auto is = [&type](const char* name) {
      return type == name || type.starts_with(std::string(name) + ":");
    };
    if (is("INT")) option->transform(in_range(kIntRange));
    if (is("UINT")) option->transform(in_range(kUnsignedIntRange));
    if (is("FLOAT")) {
      option->transform(named(CLI::Validator(
          [](std::string& text) {
            if (text.empty()) return std::string(kEmpty);
            const NumberText number = read_number(text);
            if (number.kind == NumberText::Kind::Finite) {
              text = core::format_number(number.value);
              return std::string();
            }
            if (number.kind == NumberText::Kind::OutOfRange)
              return fmt::format(
                  "expected a finite number, found {} (out of the range of a "
                  "double)",
                  text);
            return fmt::format("expected a finite number, found {}", text);
          },
          "")));
    }
  }
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    check_every_number(*command);
  }
}

}  // namespace vssga::app
