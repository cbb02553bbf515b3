#include "vssga/app/cli/cli_values.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "vssga/app/io/numbers.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::vector<double> parse_number_list(std::string_view text, std::string_view argument) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = trim(text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    const std::size_t position = values.size() + 1;
    if (item.empty()) {
      throw core::InputError(argument, "comma-separated numbers",
                             fmt::format("an empty item at position {} in \"{}\"", position, text));
    }
    const NumberText number = read_number(item);
    switch (number.kind) {
      case NumberText::Kind::Finite:
        break;
      case NumberText::Kind::NotANumber:
        throw core::InputError(argument, "comma-separated numbers",
                               fmt::format("\"{}\" at position {}", item, position));
      case NumberText::Kind::NonFinite:
        throw core::InputError(argument, "finite numbers",
                               fmt::format("{} at position {}", item, position));
      case NumberText::Kind::OutOfRange:
        throw core::InputError(
            argument, "finite numbers",
            fmt::format("{} at position {} (out of the range of a double)", item, position));
    }
    values.push_back(number.value);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return values;
}

sim::JointVector parse_joint_vector(std::string_view text, std::string_view argument) {
  const std::vector<double> values = parse_number_list(text, argument);
  if (values.size() != sim::kJointCount) {
    throw core::InputError(argument, "6 comma-separated numbers",
                           fmt::format("{} in \"{}\"", values.size(), text));
  }
  return Eigen::Map<const sim::JointVector>(values.data());
}

sim::JointVector parse_per_axis(std::string_view text, std::string_view argument) {
  const std::vector<double> values = parse_number_list(text, argument);
  if (values.size() == 1) return sim::JointVector::Constant(values[0]);
  if (values.size() != sim::kJointCount) {
    throw core::InputError(argument, "1 number (all axes) or 6 comma-separated numbers",
                           fmt::format("{} in \"{}\"", values.size(), text));
  }
  return Eigen::Map<const sim::JointVector>(values.data());
}

sim::Gains parse_gains(std::string_view kp_text, std::string_view kv_text) {
  sim::Gains gains;
  gains.kp = parse_per_axis(kp_text, "--kp");
  gains.kv = parse_per_axis(kv_text, "--kv");
  for (int i = 0; i < 6; ++i) {
    if (!(gains.kp[i] > 0))
      throw core::InputError("--kp", "gains > 0", core::format_number(gains.kp[i]));
    if (!(gains.kv[i] > 0))
      throw core::InputError("--kv", "gains > 0", core::format_number(gains.kv[i]));
  }
  return gains;
}

}  // namespace vssga::app
