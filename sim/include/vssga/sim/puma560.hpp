#pragma once
/// The built-in PUMA 560: the values of sim/data/puma560.json (Corke's mdl_puma560, standard DH),
/// compiled in so that the binary needs no data file. A test checks them against the file.

#include <optional>
#include <string_view>

#include "vssga/sim/robot_model.hpp"

namespace vssga::sim {

/// The PUMA 560 with gravity (0, 0, -9.81) m/s^2 and no tool transform.
[[nodiscard]] const RobotModel& puma560();

/// The named poses of the model file: "qz", "qr", "qs", "qn", and "qn_unittest" (the qn of the
/// toolbox's unit tests, inside the joint-3 limit). Empty for an unknown name.
[[nodiscard]] std::optional<JointVector> puma560_named_pose(std::string_view name);

/// Comma-separated list of the names accepted by puma560_named_pose, for error messages.
[[nodiscard]] std::string_view puma560_pose_names();

}  // namespace vssga::sim
