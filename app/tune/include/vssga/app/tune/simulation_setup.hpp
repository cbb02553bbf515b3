#pragma once
/// Turning command-line words into simulator settings, shared by simulate and tune.

#include <string>

#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// "rk4" or "euler"; throws core::InputError naming `argument`.
[[nodiscard]] sim::Integrator parse_integrator(const std::string& word,
                                               const std::string& argument);
/// "full", "viscous" or "none"; throws core::InputError naming `argument`.
[[nodiscard]] sim::FrictionMode parse_friction(const std::string& word,
                                               const std::string& argument);
/// "position" or "pose"; throws core::InputError naming `argument`.
[[nodiscard]] sim::ErrorMeasure parse_error_measure(const std::string& word,
                                                    const std::string& argument);

[[nodiscard]] const char* to_word(sim::Integrator integrator) noexcept;
[[nodiscard]] const char* to_word(sim::FrictionMode mode) noexcept;
[[nodiscard]] const char* to_word(sim::ErrorMeasure measure) noexcept;

}  // namespace vssga::app
