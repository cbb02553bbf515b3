#pragma once
/// Analytic inverse kinematics of a PUMA-like arm (Paul and Zhang's decomposition: shoulder
/// offset d3, elbow offset a3, spherical wrist) in a named configuration.

#include <string>
#include <string_view>

#include "vssga/sim/robot_model.hpp"

namespace vssga::sim {

/// Which of the up to eight solutions of a pose. Definitions, with W the wrist centre and
/// u = (W - O_1) . x_1 its reach along the arm plane:
/// - Right arm: u >= 0 (the wrist in front of the shoulder, as in Corke's default solution).
/// - Elbow up: the elbow lies above the shoulder-wrist line, i.e. sin(theta3 + atan2(d4, a3))
///   has the sign opposite to u.
/// - Wrist not flipped: sin(theta5) >= 0.
struct ArmConfiguration {
  enum class Arm { Right, Left } arm = Arm::Right;
  enum class Elbow { Up, Down } elbow = Elbow::Up;
  enum class Wrist { NoFlip, Flip } wrist = Wrist::NoFlip;

  friend bool operator==(const ArmConfiguration&, const ArmConfiguration&) = default;
};

/// Parses a three-letter code: r|l, u|d, n|f in this order, e.g. "run" (the default: right arm,
/// elbow up, wrist not flipped). Throws core::InputError naming `field`.
[[nodiscard]] ArmConfiguration parse_arm_configuration(std::string_view code,
                                                       std::string_view field);
[[nodiscard]] std::string to_string(const ArmConfiguration& configuration);

/// The configuration that a joint vector is in.
[[nodiscard]] ArmConfiguration configuration_of(const RobotModel& model, const JointVector& q);

/// Joint angles (each wrapped to (-pi, pi]) that put the end-effector frame at `pose`
/// (4x4, base frame) in `configuration`. At a wrist singularity (sin theta5 = 0) theta4 is 0.
/// Throws core::InputError (field "pose") for a pose the arm cannot reach, and for an arm whose
/// structure is not PUMA-like (field "robot").
[[nodiscard]] JointVector inverse_kinematics(const RobotModel& model, const Matrix4& pose,
                                             const ArmConfiguration& configuration);

}  // namespace vssga::sim
