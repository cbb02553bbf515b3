#include "vssga/sim/controller.hpp"

#include <utility>

#include "vssga/core/error.hpp"
#include "vssga/sim/condition_bound.hpp"

namespace vssga::sim {

Vector3 orientation_error(const Matrix3& rotation, const Matrix3& rotation_ref) {
  return 0.5 *
         (rotation.col(0).cross(rotation_ref.col(0)) + rotation.col(1).cross(rotation_ref.col(1)) +
          rotation.col(2).cross(rotation_ref.col(2)));
}

ResolvedAccelerationController::ResolvedAccelerationController(RobotModel model,
                                                               double max_condition_number)
    : model_(std::move(model)) {
  if (!(max_condition_number > 1)) {
    throw core::InputError("simulation.max_condition_number", "a bound > 1",
                           core::format_number(max_condition_number));
  }
  min_reciprocal_condition_ = 1.0 / max_condition_number;
}

ControlOutput ResolvedAccelerationController::control(const JointVector& q, const JointVector& qd,
                                                      const DesiredMotion& desired,
                                                      const Gains& gains,
                                                      ControllerWorkspace& ws) const {
  ControlOutput out;
  DynamicsWorkspace& dyn = ws.dynamics;
  compute_joint_trig(model_, q, dyn.trig);
  forward_kinematics(model_, dyn.trig, dyn.frames);
  geometric_jacobian(dyn.frames, ws.jacobian);
  out.position_m = dyn.frames.ee_position;

  out.error.head<3>() = desired.position_m - dyn.frames.ee_position;
  out.error.tail<3>() = orientation_error(dyn.frames.ee_rotation, desired.orientation);
  const Vector6 velocity = ws.jacobian * qd;
  Vector6 error_rate;
  error_rate.head<3>() = desired.velocity_mps - velocity.head<3>();
  error_rate.tail<3>() = -velocity.tail<3>();  // the desired orientation is constant

  Vector6 task_accel;
  task_accel.head<3>() = desired.acceleration_mps2;
  task_accel.tail<3>().setZero();
  task_accel += gains.kv.cwiseProduct(error_rate) + gains.kp.cwiseProduct(out.error) -
                jacobian_dot_times_qd(dyn.frames, qd);

  ws.lu.compute(ws.jacobian);
  // The estimate only where the cheap certificate cannot vouch for the condition (rarely);
  // the decision is the estimate's either way. The norm is PartialPivLU's own expression.
  const double l1_norm = ws.jacobian.cwiseAbs().colwise().sum().maxCoeff();
  if (!rcond_certainly_at_least(ws.lu, l1_norm, min_reciprocal_condition_) &&
      !(ws.lu.rcond() >= min_reciprocal_condition_)) {
    out.singular = true;
    out.tau.setZero();
    return out;
  }
  const JointVector joint_accel = ws.lu.solve(task_accel);
  // The model's RNE with motor inertia and gravity but never friction; trig is reused.
  out.tau = rigid_body_torque(model_, dyn.trig, qd, joint_accel, true) +
            model_.armature_kgm2().cwiseProduct(joint_accel);
  return out;
}

}  // namespace vssga::sim
