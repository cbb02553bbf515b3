#pragma once
/// Turning the words of the command line and of the configuration into simulator settings and
/// back, shared by simulate and tune.

#include <string>

#include "vssga/sim/simulator.hpp"
#include "vssga/sim/trajectory.hpp"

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

/// "start" or "origin" (trajectory.phase_reference); throws core::InputError naming `argument`.
[[nodiscard]] sim::PhaseReference parse_phase_reference(const std::string& word,
                                                        const std::string& argument);

/// "ideal" or "puma" (simulation.plant, --plant); throws core::InputError naming `argument`.
[[nodiscard]] sim::ServoPlant parse_plant(const std::string& word, const std::string& argument);
/// "exact", "difference" or "filtered"; throws core::InputError naming `argument`.
[[nodiscard]] sim::VelocityEstimate parse_velocity_estimate(const std::string& word,
                                                            const std::string& argument);

[[nodiscard]] const char* to_word(sim::Integrator integrator) noexcept;
[[nodiscard]] const char* to_word(sim::ServoPlant plant) noexcept;
[[nodiscard]] const char* to_word(sim::VelocityEstimate estimate) noexcept;
[[nodiscard]] const char* to_word(sim::FrictionMode mode) noexcept;
[[nodiscard]] const char* to_word(sim::ErrorMeasure measure) noexcept;
[[nodiscard]] const char* to_word(sim::PhaseReference reference) noexcept;

}  // namespace vssga::app
