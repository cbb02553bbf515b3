#pragma once
#include <CLI/CLI.hpp>

namespace vssga::app {
/// `vssga simulate`: one closed-loop run of a case with given gains; prints Ev and errors.
void register_simulate_command(CLI::App& app);
}  // namespace vssga::app
