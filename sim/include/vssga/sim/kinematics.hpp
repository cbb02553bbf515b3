#pragma once
/// Forward kinematics, the geometric Jacobian and J'(q, qd) qd of a RobotModel.
///
/// The trigonometry of a state is computed once (`JointTrig`, one sin/cos pair per joint) and
/// shared by every kernel that needs it. Nothing here allocates.

#include <array>

#include "vssga/sim/robot_model.hpp"

namespace vssga::sim {

/// cos and sin of theta_j = q_j + offset_j, for j = 0..5.
struct JointTrig {
  std::array<double, kJointCount> cos_theta{};
  std::array<double, kJointCount> sin_theta{};
};

/// Every DH frame and the end-effector frame, in base-frame axes.
/// Index k of `rotation`/`origin` is DH frame k: 0 is the base, 6 the last link frame;
/// joint j (0-based) turns about the z axis of frame j.
struct KinematicFrames {
  std::array<Matrix3, kJointCount + 1> rotation;
  std::array<Vector3, kJointCount + 1> origin;  ///< [m]
  Matrix3 ee_rotation;                          ///< end-effector frame = frame 6 * tool
  Vector3 ee_position;                          ///< [m]
};

void compute_joint_trig(const RobotModel& model, const JointVector& q, JointTrig& trig);

/// Fills all frames from the trigonometry of a state.
void forward_kinematics(const RobotModel& model, const JointTrig& trig, KinematicFrames& frames);

/// The end-effector pose as a 4x4 homogeneous transform in the base frame.
[[nodiscard]] Matrix4 end_effector_pose(const KinematicFrames& frames);

/// The geometric Jacobian of the end-effector origin in base-frame axes: rows 0-2 linear
/// velocity [m/s per rad/s], rows 3-5 angular velocity, so that (v, w) = J qd.
void geometric_jacobian(const KinematicFrames& frames, Matrix6& jacobian);

/// d/dt(J) qd for the same representation, so that the end-effector acceleration is
/// J qdd + J' qd (linear: classical acceleration of the end-effector origin).
[[nodiscard]] Vector6 jacobian_dot_times_qd(const KinematicFrames& frames, const JointVector& qd);

/// The end-effector velocity (v, w) = J qd without forming J.
[[nodiscard]] Vector6 end_effector_velocity(const KinematicFrames& frames, const JointVector& qd);

}  // namespace vssga::sim
