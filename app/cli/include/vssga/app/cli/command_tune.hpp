#pragma once
#include <CLI/CLI.hpp>

namespace vssga::app {
/// `vssga tune`: the main job, the method's experiment by default.
void register_tune_command(CLI::App& app);
/// `vssga verify`: reruns the shipped golden runs and reports any difference.
void register_verify_command(CLI::App& app);
}  // namespace vssga::app
