#include "replay_state.hpp"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace vssga::app::pagmo_adapter {

std::string hex_of_costs(std::span<const double> costs) {
  std::string out;
  out.reserve(costs.size() * 16);
  for (const double c : costs) out += fmt::format("{:016x}", std::bit_cast<std::uint64_t>(c));
  return out;
}

std::vector<double> costs_of_hex(std::string_view text) {
  if (text.size() % 16 != 0) {
    throw std::invalid_argument(fmt::format(
        "\"baseline.costs\": expected 16 hex digits per cost, found {} characters", text.size()));
  }
  std::vector<double> out;
  out.reserve(text.size() / 16);
  for (std::size_t at = 0; at < text.size(); at += 16) {
    std::uint64_t bits = 0;
    const char* first = text.data() + at;
    const auto [end, error] = std::from_chars(first, first + 16, bits, 16);
    if (error != std::errc() || end != first + 16) {
      throw std::invalid_argument(fmt::format(
          "\"baseline.costs\": expected 16 hex digits, found \"{}\"", text.substr(at, 16)));
    }
    // Every cost handed to pagmo was finite (ContainedProblem); a NaN would break its sorting.
    const double cost = std::bit_cast<double>(bits);
    if (!std::isfinite(cost)) {
      throw std::invalid_argument(
          fmt::format("\"baseline.costs\": cost {} is {}, expected a finite cost", at / 16, cost));
    }
    out.push_back(cost);
  }
  return out;
}

SavedRun parse_saved_run(std::string_view text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("\"baseline\": not JSON ({})", e.what()));
  }
  const auto field = [&j](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key))
      throw std::invalid_argument(fmt::format("\"baseline\": no field \"{}\"", key));
    return j[key];
  };
  const auto text_of = [&field](const char* key) {
    const nlohmann::json& v = field(key);
    if (!v.is_string())
      throw std::invalid_argument(
          fmt::format("\"baseline.{}\": expected a string, found {}", key, v.type_name()));
    return v.get<std::string>();
  };
  if (const std::string format = text_of("format"); format != kSavedFormat) {
    throw std::invalid_argument(
        fmt::format("\"baseline.format\": expected {}, found {}", kSavedFormat, format));
  }
  SavedRun saved;
  saved.algorithm = text_of("algorithm");
  saved.pagmo_version = text_of("pagmo_version");
  saved.points_hash = text_of("points_fnv1a");
  const nlohmann::json& calls = field("evolve_calls");
  if (!calls.is_number_unsigned())
    throw std::invalid_argument(
        fmt::format("\"baseline.evolve_calls\": expected a count, found {}", calls.type_name()));
  saved.evolve_calls = calls.get<std::size_t>();
  saved.costs = costs_of_hex(text_of("costs"));
  return saved;
}

}  // namespace vssga::app::pagmo_adapter
