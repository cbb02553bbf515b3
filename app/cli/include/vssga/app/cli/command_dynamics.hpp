#pragma once
#include <CLI/CLI.hpp>

namespace vssga::app {
/// `vssga dynamics`: one JSON object with the model's quantities at a state, for
/// cross-checking the model from outside tools.
void register_dynamics_command(CLI::App& app);
}  // namespace vssga::app
