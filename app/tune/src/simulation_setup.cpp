#include "vssga/app/tune/simulation_setup.hpp"

#include <fmt/format.h>

#include "vssga/core/error.hpp"

namespace vssga::app {

sim::Integrator parse_integrator(const std::string& word, const std::string& argument) {
  if (word == "rk4") return sim::Integrator::Rk4;
  if (word == "euler") return sim::Integrator::SemiImplicitEuler;
  throw core::InputError(argument, "rk4 or euler", fmt::format("\"{}\"", word));
}

sim::FrictionMode parse_friction(const std::string& word, const std::string& argument) {
  if (word == "full") return sim::FrictionMode::Full;
  if (word == "viscous") return sim::FrictionMode::Viscous;
  if (word == "none") return sim::FrictionMode::None;
  throw core::InputError(argument, "full, viscous or none", fmt::format("\"{}\"", word));
}

sim::ServoPlant parse_plant(const std::string& word, const std::string& argument) {
  if (word == "ideal") return sim::ServoPlant::Ideal;
  if (word == "puma") return sim::ServoPlant::Puma;
  throw core::InputError(argument, "ideal or puma", fmt::format("\"{}\"", word));
}

sim::VelocityEstimate parse_velocity_estimate(const std::string& word,
                                              const std::string& argument) {
  if (word == "exact") return sim::VelocityEstimate::Exact;
  if (word == "difference") return sim::VelocityEstimate::Difference;
  if (word == "filtered") return sim::VelocityEstimate::Filtered;
  throw core::InputError(argument, "exact, difference or filtered", fmt::format("\"{}\"", word));
}

const char* to_word(sim::ServoPlant plant) noexcept {
  return plant == sim::ServoPlant::Puma ? "puma" : "ideal";
}

const char* to_word(sim::VelocityEstimate estimate) noexcept {
  switch (estimate) {
    case sim::VelocityEstimate::Exact:
      return "exact";
    case sim::VelocityEstimate::Difference:
      return "difference";
    case sim::VelocityEstimate::Filtered:
      return "filtered";
  }
  return "exact";
}

sim::ErrorMeasure parse_error_measure(const std::string& word, const std::string& argument) {
  if (word == "position") return sim::ErrorMeasure::Position;
  if (word == "pose") return sim::ErrorMeasure::Pose;
  throw core::InputError(argument, "position or pose", fmt::format("\"{}\"", word));
}

sim::PhaseReference parse_phase_reference(const std::string& word, const std::string& argument) {
  if (word == "start") return sim::PhaseReference::Start;
  if (word == "origin") return sim::PhaseReference::Origin;
  throw core::InputError(argument, "start or origin", fmt::format("\"{}\"", word));
}

const char* to_word(sim::Integrator integrator) noexcept {
  return integrator == sim::Integrator::Rk4 ? "rk4" : "euler";
}

const char* to_word(sim::FrictionMode mode) noexcept {
  switch (mode) {
    case sim::FrictionMode::Full:
      return "full";
    case sim::FrictionMode::Viscous:
      return "viscous";
    case sim::FrictionMode::None:
      return "none";
  }
  return "full";
}

const char* to_word(sim::ErrorMeasure measure) noexcept {
  return measure == sim::ErrorMeasure::Position ? "position" : "pose";
}

const char* to_word(sim::PhaseReference reference) noexcept {
  return reference == sim::PhaseReference::Start ? "start" : "origin";
}

}  // namespace vssga::app
