#pragma once
/// Inverse and forward dynamics of a RobotModel:
///
///     M(q) qdd + C(q, qd) qd + g(q) + F(qd) = tau,     M including diag(Jm G^2),
///
/// by recursive Newton-Euler (inverse dynamics, bias terms) and the composite-rigid-body
/// method (M(q)). Every function takes an explicit DynamicsWorkspace, the only mutable state;
/// the model is shared read-only. No function allocates; all are thread-safe on distinct
/// workspaces.

#include <Eigen/Cholesky>

#include "vssga/sim/kinematics.hpp"
#include "vssga/sim/loop_enums.hpp"

namespace vssga::sim {

/// Switches for the terms of inverse and forward dynamics.
struct DynamicsOptions {
  bool gravity = true;        ///< include g(q)
  bool motor_inertia = true;  ///< include the armature diag(Jm G^2)
  FrictionMode friction = FrictionMode::Full;
};

/// Per-call scratch of the dynamics kernels (Pinocchio's Model/Data split): the trigonometry
/// and frames of the last state, and the factorisation of M. Reuse one per thread.
struct DynamicsWorkspace {
  JointTrig trig;
  KinematicFrames frames;
  Matrix6 mass;
  Eigen::LLT<Matrix6> mass_factor;
};

/// Joint friction torque, the torque the actuator must supply to overcome friction:
/// B G^2 qd + |G| Tc(sign qd); the Coulomb term is exactly 0 where qd == 0.
[[nodiscard]] JointVector friction_torque(const RobotModel& model, const JointVector& qd,
                                          FrictionMode mode);

/// Rigid-body inverse dynamics by recursive Newton-Euler on the trigonometry of a state:
/// M_rigid qdd + C qd (+ g(q) when `with_gravity`). No armature, no friction.
[[nodiscard]] JointVector rigid_body_torque(const RobotModel& model, const JointTrig& trig,
                                            const JointVector& qd, const JointVector& qdd,
                                            bool with_gravity);

/// Full inverse dynamics tau(q, qd, qdd) with the terms chosen by `options`.
[[nodiscard]] JointVector inverse_dynamics(const RobotModel& model, const JointVector& q,
                                           const JointVector& qd, const JointVector& qdd,
                                           const DynamicsOptions& options, DynamicsWorkspace& ws);

/// Joint-space inertia M(q) from the frames already in `ws.frames` (composite rigid bodies).
void mass_matrix_from_frames(const RobotModel& model, const KinematicFrames& frames,
                             bool with_armature, Matrix6& mass);

/// Joint-space inertia M(q), with the armature diag(Jm G^2) when `with_armature`.
[[nodiscard]] Matrix6 mass_matrix(const RobotModel& model, const JointVector& q, bool with_armature,
                                  DynamicsWorkspace& ws);

/// The gravity torque g(q) that holds the arm still.
[[nodiscard]] JointVector gravity_torque(const RobotModel& model, const JointVector& q,
                                         DynamicsWorkspace& ws);

/// The Coriolis and centrifugal torque C(q, qd) qd.
[[nodiscard]] JointVector coriolis_torque(const RobotModel& model, const JointVector& q,
                                          const JointVector& qd, DynamicsWorkspace& ws);

/// The bias h(q, qd) = C(q, qd) qd + g(q).
[[nodiscard]] JointVector bias_torque(const RobotModel& model, const JointVector& q,
                                      const JointVector& qd, DynamicsWorkspace& ws);

/// Forward dynamics qdd = M^-1 (tau - h - F) by Cholesky factorisation of M, with the terms
/// chosen by `options`. Leaves the state's trig and frames in `ws`.
[[nodiscard]] JointVector forward_dynamics(const RobotModel& model, const JointVector& q,
                                           const JointVector& qd, const JointVector& tau,
                                           const DynamicsOptions& options, DynamicsWorkspace& ws);

/// forward_dynamics at the configuration whose link frames are `frames` (forward_kinematics
/// of q with this model's kinematics, or of a model with bit-identical a, d, alpha and offsets:
/// the closed loop hands in the controller's frames of the same state). The same bits as
/// forward_dynamics(q); ws.trig and ws.frames are neither used nor changed, and neither are
/// the frames' end-effector pose (ee_rotation, ee_position).
[[nodiscard]] JointVector forward_dynamics_from_frames(
    const RobotModel& model, const KinematicFrames& frames, const JointVector& qd,
    const JointVector& tau, const DynamicsOptions& options, DynamicsWorkspace& ws);

}  // namespace vssga::sim
