#pragma once
/// The resolved acceleration controller, equation (2) of docs/METHOD.md:
///
///     tau = RNE_model(q, qd, a),   a = J^-1 (x''_r + Kv e' + Kp e - J' qd),
///
/// with e = (p_r - p, orientation error from rotation matrices). The controller owns its model
/// of the arm (friction never modelled); the plant's model is a different object.

#include <Eigen/LU>

#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/trajectory.hpp"

namespace vssga::sim {

/// Feedback gains per task-space axis (x, y, z, rx, ry, rz). Kv [1/s], Kp [1/s^2].
struct Gains {
  Vector6 kv = Vector6::Constant(200.0);
  Vector6 kp = Vector6::Constant(10000.0);
};

/// Scratch of one controller evaluation.
struct ControllerWorkspace {
  DynamicsWorkspace dynamics;
  Matrix6 jacobian;
  Eigen::PartialPivLU<Matrix6> lu;
};

/// Result of one control evaluation.
struct ControlOutput {
  JointVector tau;        ///< joint torque to apply [N m]
  Vector6 error;          ///< e: position error [m], orientation error [rad]
  Vector3 position_m;     ///< the actual end-effector position, for tracing
  bool singular = false;  ///< J's estimated condition number exceeded the bound: tau is unusable
};

class ResolvedAccelerationController {
 public:
  /// `model` is the controller's own model (its friction is ignored). A Jacobian whose
  /// estimated 1-norm condition number exceeds `max_condition_number` counts as singular.
  ResolvedAccelerationController(RobotModel model, double max_condition_number);

  /// Computes the torque for state (q, qd) [rad, rad/s] and the desired motion. Writes only
  /// into `ws`; thread-safe on distinct workspaces; allocates nothing.
  [[nodiscard]] ControlOutput control(const JointVector& q, const JointVector& qd,
                                      const DesiredMotion& desired, const Gains& gains,
                                      ControllerWorkspace& ws) const;

  [[nodiscard]] const RobotModel& model() const noexcept { return model_; }

 private:
  RobotModel model_;
  double min_reciprocal_condition_;
};

/// Orientation error 0.5 (n x n_r + s x s_r + a x a_r): the rotation (axis times angle, to
/// first order) that takes R to R_ref, in base-frame axes. Never uses roll-pitch-yaw angles.
[[nodiscard]] Vector3 orientation_error(const Matrix3& rotation, const Matrix3& rotation_ref);

}  // namespace vssga::sim
