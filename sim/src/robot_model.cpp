#include "vssga/sim/robot_model.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <utility>

#include "vssga/core/error.hpp"

namespace vssga::sim {
namespace {

using core::InputError;

std::string link_field(std::size_t j, const char* field) {
  return fmt::format("links[{}].{} (joint {})", j, field, j + 1);
}

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) {
    throw InputError(field, "a finite number", core::format_number(value));
  }
}

void validate_link(std::size_t j, const LinkParameters& p) {
  const double scalars[] = {p.a_m,
                            p.alpha_rad,
                            p.d_m,
                            p.offset_rad,
                            p.mass_kg,
                            p.motor_inertia_kgm2,
                            p.gear_ratio,
                            p.viscous_friction_nms,
                            p.coulomb_positive_nm,
                            p.coulomb_negative_nm,
                            p.q_min_rad,
                            p.q_max_rad};
  const char* names[] = {"a", "alpha", "d",      "offset", "m",       "Jm",
                         "G", "B",     "Tc_pos", "Tc_neg", "qlim[0]", "qlim[1]"};
  for (std::size_t i = 0; i < std::size(scalars); ++i) {
    require_finite(scalars[i], link_field(j, names[i]));
  }
  for (int i = 0; i < 3; ++i) require_finite(p.com_m[i], link_field(j, "r"));
  for (int i = 0; i < 9; ++i) require_finite(p.inertia_kgm2.data()[i], link_field(j, "I"));

  if (p.mass_kg < 0) {
    throw InputError(link_field(j, "m"), "a mass >= 0 kg", core::format_number(p.mass_kg));
  }
  if (p.motor_inertia_kgm2 < 0) {
    throw InputError(link_field(j, "Jm"), "a rotor inertia >= 0 kg m^2",
                     core::format_number(p.motor_inertia_kgm2));
  }
  if (p.gear_ratio == 0) {
    throw InputError(link_field(j, "G"), "a non-zero gear ratio", "0");
  }
  if (p.viscous_friction_nms < 0) {
    throw InputError(link_field(j, "B"), "a viscous coefficient >= 0",
                     core::format_number(p.viscous_friction_nms));
  }
  if (p.coulomb_positive_nm < 0) {
    throw InputError(link_field(j, "Tc_pos"), "a Coulomb torque >= 0 (used for qd > 0)",
                     core::format_number(p.coulomb_positive_nm));
  }
  if (p.coulomb_negative_nm > 0) {
    throw InputError(link_field(j, "Tc_neg"), "a Coulomb torque <= 0 (used for qd < 0)",
                     core::format_number(p.coulomb_negative_nm));
  }
  if (!(p.q_min_rad < p.q_max_rad)) {
    throw InputError(link_field(j, "qlim"), "lower limit < upper limit",
                     fmt::format("[{}, {}]", p.q_min_rad, p.q_max_rad));
  }
  const Matrix3& inertia = p.inertia_kgm2;
  const double scale = std::max(1.0, inertia.cwiseAbs().maxCoeff());
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw InputError(link_field(j, "I"), "a symmetric 3x3 inertia tensor",
                     fmt::format("I[0][1]={}, I[1][0]={}, I[0][2]={}, I[2][0]={}, I[1][2]={}, "
                                 "I[2][1]={}",
                                 inertia(0, 1), inertia(1, 0), inertia(0, 2), inertia(2, 0),
                                 inertia(1, 2), inertia(2, 1)));
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3> eigen(inertia, Eigen::EigenvaluesOnly);
  if (eigen.eigenvalues().minCoeff() < -1e-12 * scale) {
    throw InputError(link_field(j, "I"), "a positive semi-definite inertia tensor",
                     fmt::format("smallest eigenvalue {}", eigen.eigenvalues().minCoeff()));
  }
}

void validate_tool(const Matrix4& tool) {
  for (int i = 0; i < 16; ++i) require_finite(tool.data()[i], "tool");
  const Matrix3 rotation = tool.topLeftCorner<3, 3>();
  const double orthogonality = (rotation.transpose() * rotation - Matrix3::Identity()).norm();
  if (orthogonality > 1e-9 || std::abs(rotation.determinant() - 1.0) > 1e-9 ||
      tool.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw InputError("tool",
                     "a rigid homogeneous transform (orthonormal rotation, last row "
                     "0 0 0 1)",
                     fmt::format("rotation orthogonality error {}", orthogonality));
  }
}

}  // namespace

RobotModel::RobotModel(std::string name, std::array<LinkParameters, kJointCount> links,
                       Vector3 gravity_mps2, Matrix4 tool)
    : name_(std::move(name)), links_(links), gravity_mps2_(gravity_mps2), tool_(tool) {
  for (std::size_t j = 0; j < kJointCount; ++j) validate_link(j, links_[j]);
  for (int i = 0; i < 3; ++i) require_finite(gravity_mps2_[i], "gravity");
  validate_tool(tool_);
  has_tool_ = tool_ != Matrix4::Identity();

  for (std::size_t j = 0; j < kJointCount; ++j) {
    const LinkParameters& p = links_[j];
    const double g2 = p.gear_ratio * p.gear_ratio;
    const double g_abs = std::abs(p.gear_ratio);
    actuators_[j] = {p.motor_inertia_kgm2 * g2, p.viscous_friction_nms * g2,
                     g_abs * p.coulomb_positive_nm, g_abs * p.coulomb_negative_nm};
    constexpr double kHalfPi = 1.5707963267948966;
    if (p.alpha_rad == 0.0) {
      twist_[j] = TwistKind::Zero;
      cos_alpha_[j] = 1.0;
      sin_alpha_[j] = 0.0;
    } else if (p.alpha_rad == kHalfPi) {
      twist_[j] = TwistKind::PlusHalfPi;
      cos_alpha_[j] = 0.0;
      sin_alpha_[j] = 1.0;
    } else if (p.alpha_rad == -kHalfPi) {
      twist_[j] = TwistKind::MinusHalfPi;
      cos_alpha_[j] = 0.0;
      sin_alpha_[j] = -1.0;
    } else {
      twist_[j] = TwistKind::General;
      cos_alpha_[j] = std::cos(p.alpha_rad);
      sin_alpha_[j] = std::sin(p.alpha_rad);
    }
    const Matrix3& inertia = p.inertia_kgm2;
    diagonal_inertia_[j] = inertia(0, 1) == 0 && inertia(0, 2) == 0 && inertia(1, 2) == 0 &&
                           inertia(1, 0) == 0 && inertia(2, 0) == 0 && inertia(2, 1) == 0;
    inertia_diagonal_[j] = inertia.diagonal();
    p_star_[j] = Vector3(p.a_m, p.d_m * sin_alpha_[j], p.d_m * cos_alpha_[j]);
  }
}

JointVector RobotModel::armature_kgm2() const {
  JointVector out;
  for (std::size_t j = 0; j < kJointCount; ++j) out[j] = actuators_[j].armature_kgm2;
  return out;
}

JointVector RobotModel::q_min_rad() const {
  JointVector out;
  for (std::size_t j = 0; j < kJointCount; ++j) out[j] = links_[j].q_min_rad;
  return out;
}

JointVector RobotModel::q_max_rad() const {
  JointVector out;
  for (std::size_t j = 0; j < kJointCount; ++j) out[j] = links_[j].q_max_rad;
  return out;
}

RobotModel RobotModel::with_model_error(double mass_scale, double inertia_scale,
                                        double payload_kg) const {
  if (!(mass_scale > 0) || !std::isfinite(mass_scale)) {
    throw InputError("model_error.mass_scale", "a finite factor > 0",
                     core::format_number(mass_scale));
  }
  if (!(inertia_scale > 0) || !std::isfinite(inertia_scale)) {
    throw InputError("model_error.inertia_scale", "a finite factor > 0",
                     core::format_number(inertia_scale));
  }
  if (!(payload_kg >= 0) || !std::isfinite(payload_kg)) {
    throw InputError("model_error.payload_kg", "a finite mass >= 0 kg",
                     core::format_number(payload_kg));
  }
  std::array<LinkParameters, kJointCount> links = links_;
  for (LinkParameters& p : links) {
    p.mass_kg *= mass_scale;
    p.inertia_kgm2 *= inertia_scale;
  }
  if (payload_kg > 0) {
    // Merge a point mass at the tool origin into link 6 (parallel-axis theorem about the new
    // combined COM), so the dynamics kernels need no payload special case.
    LinkParameters& last = links.back();
    const Vector3 payload_position = tool_.block<3, 1>(0, 3);
    const double total = last.mass_kg + payload_kg;
    const Vector3 com = (last.mass_kg * last.com_m + payload_kg * payload_position) / total;
    const auto shift = [](double mass, const Vector3& d) -> Matrix3 {
      return mass * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose());
    };
    last.inertia_kgm2 = last.inertia_kgm2 + shift(last.mass_kg, last.com_m - com) +
                        shift(payload_kg, payload_position - com);
    last.com_m = com;
    last.mass_kg = total;
  }
  return RobotModel(name_ + " (model error)", links, gravity_mps2_, tool_);
}

}  // namespace vssga::sim
