#include "vssga/sim/dynamics.hpp"

namespace vssga::sim {
namespace {

/// R_j^T v: a parent-frame vector in the axes of frame j. R_j = Rz(theta) Rx(alpha).
inline Vector3 to_child(const RobotModel& model, const JointTrig& trig, std::size_t j,
                        const Vector3& v) {
  const double c = trig.cos_theta[j];
  const double s = trig.sin_theta[j];
  const double x = c * v.x() + s * v.y();
  const double y = c * v.y() - s * v.x();
  // The right-angle twists give the same values as the general formula with their exact
  // cos/sin (0, +-1), without the multiplications.
  switch (model.twist(j)) {
    case TwistKind::Zero:
      return {x, y, v.z()};
    case TwistKind::PlusHalfPi:
      return {x, v.z(), -y};
    case TwistKind::MinusHalfPi:
      return {x, -v.z(), y};
    case TwistKind::General:
      break;
  }
  const double ca = model.cos_alpha(j);
  const double sa = model.sin_alpha(j);
  return {x, ca * y + sa * v.z(), ca * v.z() - sa * y};
}

/// R_j v: a frame-j vector in the axes of frame j-1.
inline Vector3 to_parent(const RobotModel& model, const JointTrig& trig, std::size_t j,
                         const Vector3& v) {
  double y, z;
  switch (model.twist(j)) {
    case TwistKind::Zero:
      y = v.y();
      z = v.z();
      break;
    case TwistKind::PlusHalfPi:
      y = -v.z();
      z = v.y();
      break;
    case TwistKind::MinusHalfPi:
      y = v.z();
      z = -v.y();
      break;
    default: {
      const double ca = model.cos_alpha(j);
      const double sa = model.sin_alpha(j);
      y = ca * v.y() - sa * v.z();
      z = sa * v.y() + ca * v.z();
    }
  }
  const double c = trig.cos_theta[j];
  const double s = trig.sin_theta[j];
  return {c * v.x() - s * y, s * v.x() + c * y, z};
}

/// I_j v in frame-j axes, skipping the zero products of inertia where there are none.
inline Vector3 link_inertia_times(const RobotModel& model, std::size_t j, const Vector3& v) {
  if (model.inertia_is_diagonal(j)) return model.inertia_diagonal(j).cwiseProduct(v);
  return model.link(j).inertia_kgm2 * v;
}

}  // namespace

JointVector friction_torque(const RobotModel& model, const JointVector& qd, FrictionMode mode) {
  JointVector tau = JointVector::Zero();
  if (mode == FrictionMode::None) return tau;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    const JointActuator& act = model.actuator(j);
    double value = act.viscous_nms * qd[i];
    // Exactly zero velocity gets no Coulomb term: a deterministic choice at the discontinuity.
    if (mode == FrictionMode::Full) {
      if (qd[i] > 0) {
        value += act.coulomb_positive_nm;
      } else if (qd[i] < 0) {
        value += act.coulomb_negative_nm;
      }
    }
    tau[i] = value;
  }
  return tau;
}

JointVector rigid_body_torque(const RobotModel& model, const JointTrig& trig, const JointVector& qd,
                              const JointVector& qdd, bool with_gravity) {
  // Link-frame recursive Newton-Euler (Luh, Walker and Paul), as in Corke's rne_dh: quantities
  // of link j in frame j; gravity enters as an upward acceleration of the base.
  std::array<Vector3, kJointCount> force;   // m * COM acceleration
  std::array<Vector3, kJointCount> moment;  // I wd + w x (I w), about the COM
  Vector3 omega = Vector3::Zero();
  Vector3 omega_dot = Vector3::Zero();
  Vector3 accel = with_gravity ? Vector3(-model.gravity_mps2()) : Vector3(Vector3::Zero());

  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    const LinkParameters& link = model.link(j);
    // Parent-frame angular velocity/acceleration after joint j: the joint axis is z_{j-1}.
    Vector3 omega_parent = omega;
    omega_parent.z() += qd[i];
    const Vector3 omega_dot_parent =
        omega_dot + Vector3(qd[i] * omega.y(), -qd[i] * omega.x(), qdd[i]);
    omega = to_child(model, trig, j, omega_parent);
    omega_dot = to_child(model, trig, j, omega_dot_parent);
    const Vector3& p_star = model.origin_in_child(j);
    accel = omega_dot.cross(p_star) + omega.cross(omega.cross(p_star)) +
            to_child(model, trig, j, accel);
    const Vector3 com_accel =
        omega_dot.cross(link.com_m) + omega.cross(omega.cross(link.com_m)) + accel;
    force[j] = link.mass_kg * com_accel;
    moment[j] =
        link_inertia_times(model, j, omega_dot) + omega.cross(link_inertia_times(model, j, omega));
  }

  JointVector tau;
  Vector3 f = Vector3::Zero();  // force of link j on link j+1, frame j+1 axes
  Vector3 n = Vector3::Zero();  // moment of link j on link j+1 about the origin of frame j
  for (std::size_t jj = kJointCount; jj-- > 0;) {
    Vector3 f_child = Vector3::Zero();
    Vector3 n_child = Vector3::Zero();
    if (jj + 1 < kJointCount) {
      f_child = to_parent(model, trig, jj + 1, f);
      n_child = to_parent(model, trig, jj + 1, n);
    }
    const Vector3& p_star = model.origin_in_child(jj);
    const Vector3 lever_com = p_star + model.link(jj).com_m;
    f = f_child + force[jj];
    n = n_child + p_star.cross(f_child) + lever_com.cross(force[jj]) + moment[jj];
    // Joint axis z_{j-1} in frame-j axes is the third row of R_j: (0, sin alpha, cos alpha).
    tau[static_cast<Eigen::Index>(jj)] = model.sin_alpha(jj) * n.y() + model.cos_alpha(jj) * n.z();
  }
  return tau;
}

JointVector inverse_dynamics(const RobotModel& model, const JointVector& q, const JointVector& qd,
                             const JointVector& qdd, const DynamicsOptions& options,
                             DynamicsWorkspace& ws) {
  compute_joint_trig(model, q, ws.trig);
  JointVector tau = rigid_body_torque(model, ws.trig, qd, qdd, options.gravity);
  if (options.motor_inertia) tau += model.armature_kgm2().cwiseProduct(qdd);
  if (options.friction != FrictionMode::None) tau += friction_torque(model, qd, options.friction);
  return tau;
}

namespace {

/// Per-link inertial quantities in base-frame axes for one state, shared by M(q) and the
/// base-frame Newton-Euler pass of forward dynamics.
struct LinksInBase {
  std::array<Vector3, kJointCount> com;      ///< COM position [m]
  std::array<Matrix3, kJointCount> inertia;  ///< inertia about the COM [kg m^2]
};

void links_in_base(const RobotModel& model, const KinematicFrames& frames, LinksInBase& links) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Matrix3& rotation = frames.rotation[j + 1];
    links.com[j] = frames.origin[j + 1] + rotation * model.link(j).com_m;
    // R I R^T. With a diagonal I, R I is R's columns scaled: the full product's entries are the
    // same products plus exact zeros, so only the sign of an entry that is zero can differ.
    Matrix3 rotated;
    if (model.inertia_is_diagonal(j)) {
      rotated = rotation * model.inertia_diagonal(j).asDiagonal();
    } else {
      rotated.noalias() = rotation * model.link(j).inertia_kgm2;
    }
    links.inertia[j].noalias() = rotated * rotation.transpose();
  }
}

void mass_matrix_from_links(const RobotModel& model, const KinematicFrames& frames,
                            const LinksInBase& links, bool with_armature, Matrix6& mass) {
  // Composite rigid bodies in base-frame axes. For joint j, links j..5 move as one body about
  // the axis (z_j, o_j) with unit angular acceleration from rest; the wrench this needs, taken
  // about each earlier axis, is column j of M. Composite mass, first moment and inertia about
  // the base origin accumulate from the tip.
  // Entry (i, j) is z_i . (n_origin - o_i x f) = z_i . n_origin - (z_i x o_i) . f.
  std::array<Vector3, kJointCount> axis_moment;  // z_i x o_i
  for (std::size_t i = 0; i < kJointCount; ++i) {
    axis_moment[i] = frames.rotation[i].col(2).cross(frames.origin[i]);
  }
  double composite_mass = 0.0;
  Vector3 first_moment = Vector3::Zero();       // sum m c
  Matrix3 inertia_at_origin = Matrix3::Zero();  // sum I about the base origin
  for (std::size_t jj = kJointCount; jj-- > 0;) {
    const double m = model.link(jj).mass_kg;
    const Vector3& com = links.com[jj];
    composite_mass += m;
    first_moment += m * com;
    inertia_at_origin += links.inertia[jj];
    inertia_at_origin += m * (com.squaredNorm() * Matrix3::Identity() - com * com.transpose());

    const Vector3 axis = frames.rotation[jj].col(2);
    const Vector3 origin_accel = -axis_moment[jj];  // o x z: the base-origin point's acceleration
    const Vector3 f = composite_mass * origin_accel + axis.cross(first_moment);
    const Vector3 n_origin = inertia_at_origin * axis + first_moment.cross(origin_accel);
    const auto col = static_cast<Eigen::Index>(jj);
    for (std::size_t ii = 0; ii <= jj; ++ii) {
      const double value = frames.rotation[ii].col(2).dot(n_origin) - axis_moment[ii].dot(f);
      const auto row = static_cast<Eigen::Index>(ii);
      mass(row, col) = value;
      mass(col, row) = value;
    }
  }
  if (with_armature) mass.diagonal() += model.armature_kgm2();
}

/// C(q, qd) qd (+ g(q)) by Newton-Euler in base-frame axes, reusing the frames and base-frame
/// inertias that M(q) needed anyway: no frame-to-frame rotations. qdd = 0.
JointVector bias_in_base(const RobotModel& model, const KinematicFrames& frames,
                         const LinksInBase& links, const JointVector& qd, bool with_gravity) {
  std::array<Vector3, kJointCount> force;
  std::array<Vector3, kJointCount> moment;  // about the COM
  Vector3 omega = Vector3::Zero();
  Vector3 omega_dot = Vector3::Zero();
  // Acceleration of the origin of frame j (a point of both link j-1 and link j).
  Vector3 accel = with_gravity ? Vector3(-model.gravity_mps2()) : Vector3(Vector3::Zero());
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vector3 axis_rate = frames.rotation[j].col(2) * qd[static_cast<Eigen::Index>(j)];
    omega_dot += omega.cross(axis_rate);
    omega += axis_rate;
    const Vector3 to_com = links.com[j] - frames.origin[j];
    const Vector3 com_accel = accel + omega_dot.cross(to_com) + omega.cross(omega.cross(to_com));
    force[j] = model.link(j).mass_kg * com_accel;
    moment[j] = links.inertia[j] * omega_dot + omega.cross(links.inertia[j] * omega);
    const Vector3 lever = frames.origin[j + 1] - frames.origin[j];
    accel += omega_dot.cross(lever) + omega.cross(omega.cross(lever));
  }
  JointVector tau;
  Vector3 f = Vector3::Zero();  // force on link j+1 from link j
  Vector3 n = Vector3::Zero();  // its moment about the origin of frame j+1
  for (std::size_t jj = kJointCount; jj-- > 0;) {
    const Vector3& o = frames.origin[jj];
    n += (frames.origin[jj + 1] - o).cross(f) + (links.com[jj] - o).cross(force[jj]) + moment[jj];
    f += force[jj];
    tau[static_cast<Eigen::Index>(jj)] = frames.rotation[jj].col(2).dot(n);
  }
  return tau;
}

}  // namespace

void mass_matrix_from_frames(const RobotModel& model, const KinematicFrames& frames,
                             bool with_armature, Matrix6& mass) {
  LinksInBase links;
  links_in_base(model, frames, links);
  mass_matrix_from_links(model, frames, links, with_armature, mass);
}

Matrix6 mass_matrix(const RobotModel& model, const JointVector& q, bool with_armature,
                    DynamicsWorkspace& ws) {
  compute_joint_trig(model, q, ws.trig);
  forward_kinematics(model, ws.trig, ws.frames);
  mass_matrix_from_frames(model, ws.frames, with_armature, ws.mass);
  return ws.mass;
}

JointVector gravity_torque(const RobotModel& model, const JointVector& q, DynamicsWorkspace& ws) {
  compute_joint_trig(model, q, ws.trig);
  return rigid_body_torque(model, ws.trig, JointVector::Zero(), JointVector::Zero(), true);
}

JointVector coriolis_torque(const RobotModel& model, const JointVector& q, const JointVector& qd,
                            DynamicsWorkspace& ws) {
  compute_joint_trig(model, q, ws.trig);
  return rigid_body_torque(model, ws.trig, qd, JointVector::Zero(), false);
}

JointVector bias_torque(const RobotModel& model, const JointVector& q, const JointVector& qd,
                        DynamicsWorkspace& ws) {
  compute_joint_trig(model, q, ws.trig);
  return rigid_body_torque(model, ws.trig, qd, JointVector::Zero(), true);
}

JointVector forward_dynamics(const RobotModel& model, const JointVector& q, const JointVector& qd,
                             const JointVector& tau, const DynamicsOptions& options,
                             DynamicsWorkspace& ws) {
  compute_joint_trig(model, q, ws.trig);
  forward_kinematics(model, ws.trig, ws.frames);
  return forward_dynamics_from_frames(model, ws.frames, qd, tau, options, ws);
}

JointVector forward_dynamics_from_frames(const RobotModel& model, const KinematicFrames& frames,
                                         const JointVector& qd, const JointVector& tau,
                                         const DynamicsOptions& options, DynamicsWorkspace& ws) {
  LinksInBase links;
  links_in_base(model, frames, links);
  mass_matrix_from_links(model, frames, links, options.motor_inertia, ws.mass);
  JointVector rhs = tau - bias_in_base(model, frames, links, qd, options.gravity);
  if (options.friction != FrictionMode::None) rhs -= friction_torque(model, qd, options.friction);
  ws.mass_factor.compute(ws.mass);
  return ws.mass_factor.solve(rhs);
}

}  // namespace vssga::sim
