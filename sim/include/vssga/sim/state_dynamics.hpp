#pragma once
/// Every dynamic quantity of one robot state at once: what `vssga dynamics` prints and
/// `vssga.dynamics` returns, computed in one place so the two front ends cannot drift apart.

#include <array>
#include <string_view>
#include <vector>

#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/kinematics.hpp"
#include "vssga/sim/robot_model.hpp"
#include "vssga/sim/types.hpp"

namespace vssga::sim {

/// The dynamics of one state (q [rad], qd [rad/s], qdd [rad/s^2]):
/// tau = M qdd + coriolis + gravity + friction.
struct StateDynamics {
  JointVector tau;       ///< inverse dynamics [N m] (motor inertia and friction per the options)
  Matrix6 mass;          ///< M(q) [kg m^2], with the armature when the options include it
  JointVector gravity;   ///< g(q) [N m]
  JointVector coriolis;  ///< C(q, qd) qd [N m]
  JointVector friction;  ///< friction torque at qd [N m] (zero when the options exclude it)
  Matrix4 pose;          ///< end-effector pose in the base frame (translation [m])
  Matrix6 jacobian;      ///< geometric Jacobian (linear rows first) at q
  Vector6 jdot_qd;       ///< J'(q, qd) qd [m/s^2; rad/s^2]
};

/// The names the front ends give the fields, in the order they print them.
inline constexpr std::array<std::string_view, 8> kStateDynamicsNames = {
    "tau", "M", "gravity", "coriolis", "friction", "pose", "jacobian", "jdot_qd"};

/// Calls visit(name, matrix) for every field, in the order and with the names of
/// kStateDynamicsNames (matrix: the field's Eigen vector or matrix), for front ends that turn
/// each field into their own type (JSON, NumPy).
template <class Visitor>
void for_each_field(const StateDynamics& d, Visitor&& visit) {
  visit(kStateDynamicsNames[0], d.tau);
  visit(kStateDynamicsNames[1], d.mass);
  visit(kStateDynamicsNames[2], d.gravity);
  visit(kStateDynamicsNames[3], d.coriolis);
  visit(kStateDynamicsNames[4], d.friction);
  visit(kStateDynamicsNames[5], d.pose);
  visit(kStateDynamicsNames[6], d.jacobian);
  visit(kStateDynamicsNames[7], d.jdot_qd);
}

[[nodiscard]] StateDynamics state_dynamics(const RobotModel& model, const JointVector& q,
                                           const JointVector& qd, const JointVector& qdd,
                                           const DynamicsOptions& options);

/// The names (of kStateDynamicsNames, in that order) of the fields holding a non-finite value:
/// finite inputs can still overflow (|qd| = 1e200 squares to inf). Empty when all are finite.
[[nodiscard]] std::vector<std::string_view> non_finite_fields(const StateDynamics& d);

}  // namespace vssga::sim
