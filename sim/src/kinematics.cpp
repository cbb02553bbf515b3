#include "vssga/sim/kinematics.hpp"

#include <cmath>

#include "vssga/sim/sin_cos.hpp"

namespace vssga::sim {

void compute_joint_trig(const RobotModel& model, const JointVector& q, JointTrig& trig) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const SinCos sc = sin_cos(q[static_cast<Eigen::Index>(j)] + model.link(j).offset_rad);
    trig.cos_theta[j] = sc.cos;
    trig.sin_theta[j] = sc.sin;
  }
}

void forward_kinematics(const RobotModel& model, const JointTrig& trig, KinematicFrames& frames) {
  frames.rotation[0].setIdentity();
  frames.origin[0].setZero();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    // R_j = R_{j-1} Rz(theta) Rx(alpha), written column by column to skip the zeros.
    const Matrix3& parent = frames.rotation[j];
    const double c = trig.cos_theta[j];
    const double s = trig.sin_theta[j];
    const Vector3 x = c * parent.col(0) + s * parent.col(1);
    const Vector3 y_rotated = c * parent.col(1) - s * parent.col(0);
    Matrix3& child = frames.rotation[j + 1];
    child.col(0) = x;
    // The right-angle twists are the general case with exact cos/sin alpha in {0, +-1}.
    switch (model.twist(j)) {
      case TwistKind::Zero:
        child.col(1) = y_rotated;
        child.col(2) = parent.col(2);
        break;
      case TwistKind::PlusHalfPi:
        child.col(1) = parent.col(2);
        child.col(2) = -y_rotated;
        break;
      case TwistKind::MinusHalfPi:
        child.col(1) = -parent.col(2);
        child.col(2) = y_rotated;
        break;
      case TwistKind::General: {
        const double ca = model.cos_alpha(j);
        const double sa = model.sin_alpha(j);
        child.col(1) = ca * y_rotated + sa * parent.col(2);
        child.col(2) = ca * parent.col(2) - sa * y_rotated;
        break;
      }
    }
    const LinkParameters& link = model.link(j);
    frames.origin[j + 1] = frames.origin[j] + link.a_m * x + link.d_m * parent.col(2);
  }
  if (model.has_tool()) {
    const Matrix4& tool = model.tool();
    frames.ee_rotation.noalias() = frames.rotation[kJointCount] * tool.topLeftCorner<3, 3>();
    frames.ee_position.noalias() =
        frames.origin[kJointCount] + frames.rotation[kJointCount] * tool.block<3, 1>(0, 3);
  } else {
    frames.ee_rotation = frames.rotation[kJointCount];
    frames.ee_position = frames.origin[kJointCount];
  }
}

Matrix4 end_effector_pose(const KinematicFrames& frames) {
  Matrix4 pose = Matrix4::Identity();
  pose.topLeftCorner<3, 3>() = frames.ee_rotation;
  pose.block<3, 1>(0, 3) = frames.ee_position;
  return pose;
}

void geometric_jacobian(const KinematicFrames& frames, Matrix6& jacobian) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vector3 axis = frames.rotation[j].col(2);
    const auto column = static_cast<Eigen::Index>(j);
    jacobian.block<3, 1>(0, column) = axis.cross(frames.ee_position - frames.origin[j]);
    jacobian.block<3, 1>(3, column) = axis;
  }
}

Vector6 end_effector_velocity(const KinematicFrames& frames, const JointVector& qd) {
  Vector3 omega = Vector3::Zero();
  Vector3 velocity = Vector3::Zero();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vector3 axis = frames.rotation[j].col(2);
    const double rate = qd[static_cast<Eigen::Index>(j)];
    velocity += rate * axis.cross(frames.ee_position - frames.origin[j]);
    omega += rate * axis;
  }
  Vector6 out;
  out << velocity, omega;
  return out;
}

Vector6 jacobian_dot_times_qd(const KinematicFrames& frames, const JointVector& qd) {
  // Acceleration of the end effector with qdd = 0, propagated link by link. Frame j-1's origin
  // lies on joint j's axis, so it is a point of both links j-1 and j.
  Vector3 omega = Vector3::Zero();
  Vector3 omega_dot = Vector3::Zero();
  Vector3 accel = Vector3::Zero();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vector3 axis_rate = frames.rotation[j].col(2) * qd[static_cast<Eigen::Index>(j)];
    omega_dot += omega.cross(axis_rate);
    omega += axis_rate;
    const Vector3 lever = frames.origin[j + 1] - frames.origin[j];
    accel += omega_dot.cross(lever) + omega.cross(omega.cross(lever));
  }
  const Vector3 tool_lever = frames.ee_position - frames.origin[kJointCount];
  accel += omega_dot.cross(tool_lever) + omega.cross(omega.cross(tool_lever));
  Vector6 out;
  out << accel, omega_dot;
  return out;
}

}  // namespace vssga::sim
