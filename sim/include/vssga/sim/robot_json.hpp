#pragma once
/// Loading a robot from a JSON document with the schema of sim/data/puma560.json.

#include <string_view>

#include "vssga/sim/robot_model.hpp"

namespace vssga::sim {

/// Parses `json_text` (the contents of a robot file) into a validated RobotModel.
///
/// Required: `links`, an array of exactly 6 objects, each with numbers `a`, `alpha`, `d`, `m`,
/// `Jm`, `G`, `B`, `Tc_pos`, `Tc_neg`, a 3-vector `r`, a 3x3 `I` and a 2-vector `qlim` [rad].
/// Optional: `name`, `offset` (0), `joint_type` (must be "revolute"),
/// `gravity.physical_acceleration_of_gravity_in_base_frame` ((0,0,-9.81)), `tool` (4x4,
/// identity). Other keys are documentation and are ignored.
/// Throws core::InputError naming the offending field, e.g. "links[2].m (joint 3): expected a
/// mass >= 0 kg, found -1".
[[nodiscard]] RobotModel robot_model_from_json(std::string_view json_text);

}  // namespace vssga::sim
