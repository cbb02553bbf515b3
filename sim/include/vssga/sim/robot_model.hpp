#pragma once
/// Immutable parameters of a 6-joint revolute serial arm in standard Denavit-Hartenberg form.
///
/// Conventions (sim/data/README.md): link j has A_j(q_j) = Rz(q_j + offset_j) Tz(d_j) Tx(a_j)
/// Rx(alpha_j); frame j sits at the distal end of link j. Inertial parameters of link j are in
/// frame j: `com_m` from the frame-j origin, `inertia_kgm2` about the COM. Motor parameters are
/// on the motor side; only G^2 and |G| enter the dynamics, through the joint-side values that
/// the model precomputes.

#include <array>
#include <string>

#include "vssga/sim/loop_enums.hpp"
#include "vssga/sim/types.hpp"

namespace vssga::sim {

/// One link and its actuator, as written in a robot file.
struct LinkParameters {
  double a_m = 0.0;                        ///< DH link length a [m]
  double alpha_rad = 0.0;                  ///< DH link twist alpha [rad]
  double d_m = 0.0;                        ///< DH link offset d [m]
  double offset_rad = 0.0;                 ///< joint angle offset: theta = q + offset [rad]
  double mass_kg = 0.0;                    ///< link mass [kg], >= 0
  Vector3 com_m = Vector3::Zero();         ///< COM in frame j from its origin [m]
  Matrix3 inertia_kgm2 = Matrix3::Zero();  ///< inertia about the COM, frame-j axes, PSD
  double motor_inertia_kgm2 = 0.0;         ///< rotor inertia Jm, motor side [kg m^2], >= 0
  double gear_ratio = 1.0;                 ///< G = motor angle / joint angle (sign irrelevant)
  double viscous_friction_nms = 0.0;       ///< B, motor side [N m s/rad], >= 0
  double coulomb_positive_nm = 0.0;        ///< Tc+, motor side, used when qd > 0 [N m], >= 0
  double coulomb_negative_nm = 0.0;        ///< Tc-, motor side, used when qd < 0 [N m], <= 0
  double q_min_rad = -3.141592653589793;   ///< lower joint limit [rad]
  double q_max_rad = 3.141592653589793;    ///< upper joint limit [rad]
};

/// Joint-side actuator terms, precomputed from LinkParameters.
struct JointActuator {
  double armature_kgm2;        ///< Jm G^2 [kg m^2], added to the diagonal of M(q)
  double viscous_nms;          ///< B G^2 [N m s/rad]
  double coulomb_positive_nm;  ///< |G| Tc+ [N m]
  double coulomb_negative_nm;  ///< |G| Tc- [N m]
};

/// Immutable robot description. Construction validates every parameter (throws
/// core::InputError naming the field) and precomputes constant per-link quantities, so the
/// kinematics and dynamics kernels do no validation and no trigonometry of constants.
/// Safe to share between threads.
class RobotModel {
 public:
  /// Validates and stores. `gravity_mps2` is the physical acceleration of gravity in the base
  /// frame, e.g. (0, 0, -9.81). `tool` is the end-effector frame in frame 6 (identity: none).
  RobotModel(std::string name, std::array<LinkParameters, kJointCount> links, Vector3 gravity_mps2,
             Matrix4 tool = Matrix4::Identity());

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const LinkParameters& link(std::size_t j) const { return links_[j]; }
  [[nodiscard]] const std::array<LinkParameters, kJointCount>& links() const noexcept {
    return links_;
  }
  [[nodiscard]] const JointActuator& actuator(std::size_t j) const { return actuators_[j]; }
  [[nodiscard]] const Vector3& gravity_mps2() const noexcept { return gravity_mps2_; }
  [[nodiscard]] const Matrix4& tool() const noexcept { return tool_; }
  [[nodiscard]] bool has_tool() const noexcept { return has_tool_; }

  /// cos(alpha_j), sin(alpha_j), precomputed; exactly 0 and +-1 for the right-angle twists
  /// (std::cos(pi/2) is 6e-17, not 0), so every kernel sees the same exact rotation.
  [[nodiscard]] double cos_alpha(std::size_t j) const { return cos_alpha_[j]; }
  [[nodiscard]] double sin_alpha(std::size_t j) const { return sin_alpha_[j]; }
  [[nodiscard]] TwistKind twist(std::size_t j) const { return twist_[j]; }
  /// True when link j's inertia tensor has no products of inertia (so I v = diag(I) .* v).
  [[nodiscard]] bool inertia_is_diagonal(std::size_t j) const { return diagonal_inertia_[j]; }
  [[nodiscard]] const Vector3& inertia_diagonal(std::size_t j) const {
    return inertia_diagonal_[j];
  }
  /// Origin of frame j relative to frame j-1, in frame-j axes: (a, d sin alpha, d cos alpha).
  [[nodiscard]] const Vector3& origin_in_child(std::size_t j) const { return p_star_[j]; }

  /// The joint-side armature diag(Jm G^2).
  [[nodiscard]] JointVector armature_kgm2() const;
  [[nodiscard]] JointVector q_min_rad() const;
  [[nodiscard]] JointVector q_max_rad() const;

  /// A copy with every link mass scaled by `mass_scale`, every link inertia (and first moment,
  /// consistently) by `inertia_scale`, and a point payload of `payload_kg` at the tool origin
  /// added to link 6. Used for the controller's imperfect model.
  [[nodiscard]] RobotModel with_model_error(double mass_scale, double inertia_scale,
                                            double payload_kg) const;

 private:
  std::string name_;
  std::array<LinkParameters, kJointCount> links_;
  std::array<JointActuator, kJointCount> actuators_{};
  std::array<double, kJointCount> cos_alpha_{};
  std::array<double, kJointCount> sin_alpha_{};
  std::array<TwistKind, kJointCount> twist_{};
  std::array<bool, kJointCount> diagonal_inertia_{};
  std::array<Vector3, kJointCount> inertia_diagonal_{};
  std::array<Vector3, kJointCount> p_star_{};
  Vector3 gravity_mps2_;
  Matrix4 tool_;
  bool has_tool_ = false;
};

}  // namespace vssga::sim
