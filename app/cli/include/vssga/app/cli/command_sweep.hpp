#pragma once
#include <CLI/CLI.hpp>

namespace vssga::app {
/// `vssga sweep` (runs a sweep file's runs, serially or under mpirun) and `vssga sweep merge`.
void register_sweep_command(CLI::App& app);
/// `vssga report DIR`: statistics and plots of a finished sweep (VSS on against off).
void register_report_command(CLI::App& app);
}  // namespace vssga::app
