#include "vssga/sim/state_dynamics.hpp"

namespace vssga::sim {

StateDynamics state_dynamics(const RobotModel& model, const JointVector& q, const JointVector& qd,
                             const JointVector& qdd, const DynamicsOptions& options) {
  DynamicsWorkspace ws;
  StateDynamics d;
  d.tau = inverse_dynamics(model, q, qd, qdd, options, ws);
  d.mass = mass_matrix(model, q, options.motor_inertia, ws);
  d.gravity = gravity_torque(model, q, ws);
  d.coriolis = coriolis_torque(model, q, qd, ws);
  d.friction = friction_torque(model, qd, options.friction);
  compute_joint_trig(model, q, ws.trig);
  forward_kinematics(model, ws.trig, ws.frames);
  d.pose = end_effector_pose(ws.frames);
  geometric_jacobian(ws.frames, d.jacobian);
  d.jdot_qd = jacobian_dot_times_qd(ws.frames, qd);
  return d;
}

std::vector<std::string_view> non_finite_fields(const StateDynamics& d) {
  std::vector<std::string_view> names;
  for_each_field(d, [&](std::string_view name, const auto& value) {
    if (!value.allFinite()) names.push_back(name);
  });
  return names;
}

}  // namespace vssga::sim
