#include "vssga/sim/inverse_kinematics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "vssga/core/error.hpp"
#include "vssga/sim/kinematics.hpp"

namespace vssga::sim {
namespace {

using core::InputError;
constexpr double kPi = std::numbers::pi;

double wrap_angle(double angle) {
  double wrapped = std::remainder(angle, 2 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2 * kPi;
  return wrapped;
}

void require_puma_structure(const RobotModel& model) {
  const double expected_alpha[kJointCount] = {kPi / 2, 0, -kPi / 2, kPi / 2, -kPi / 2, 0};
  constexpr double kTol = 1e-12;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (std::abs(model.link(j).alpha_rad - expected_alpha[j]) > kTol) {
      throw InputError("robot",
                       "a PUMA-like arm for inverse kinematics (alpha = pi/2, 0, "
                       "-pi/2, pi/2, -pi/2, 0)",
                       fmt::format("links[{}].alpha = {}", j, model.link(j).alpha_rad));
    }
  }
  const struct {
    std::size_t link;
    double value;
    const char* name;
  } zeros[] = {{0, model.link(0).a_m, "a"}, {1, model.link(1).d_m, "d"},
               {3, model.link(3).a_m, "a"}, {4, model.link(4).a_m, "a"},
               {4, model.link(4).d_m, "d"}, {5, model.link(5).a_m, "a"}};
  for (const auto& z : zeros) {
    if (std::abs(z.value) > kTol) {
      throw InputError("robot", "a PUMA-like arm with a spherical wrist for inverse kinematics",
                       fmt::format("links[{}].{} = {} (must be 0)", z.link, z.name, z.value));
    }
  }
}

std::string describe_pose(const Vector3& p) {
  return fmt::format("position ({:.6g}, {:.6g}, {:.6g}) m", p.x(), p.y(), p.z());
}

}  // namespace

ArmConfiguration parse_arm_configuration(std::string_view code, std::string_view field) {
  const auto bad = [&] {
    return InputError(field, "a configuration code of three letters r|l, u|d, n|f (e.g. \"run\")",
                      fmt::format("\"{}\"", code));
  };
  if (code.size() != 3) throw bad();
  ArmConfiguration c;
  switch (code[0]) {
    case 'r':
      c.arm = ArmConfiguration::Arm::Right;
      break;
    case 'l':
      c.arm = ArmConfiguration::Arm::Left;
      break;
    default:
      throw bad();
  }
  switch (code[1]) {
    case 'u':
      c.elbow = ArmConfiguration::Elbow::Up;
      break;
    case 'd':
      c.elbow = ArmConfiguration::Elbow::Down;
      break;
    default:
      throw bad();
  }
  switch (code[2]) {
    case 'n':
      c.wrist = ArmConfiguration::Wrist::NoFlip;
      break;
    case 'f':
      c.wrist = ArmConfiguration::Wrist::Flip;
      break;
    default:
      throw bad();
  }
  return c;
}

std::string to_string(const ArmConfiguration& c) {
  std::string out;
  out += c.arm == ArmConfiguration::Arm::Right ? 'r' : 'l';
  out += c.elbow == ArmConfiguration::Elbow::Up ? 'u' : 'd';
  out += c.wrist == ArmConfiguration::Wrist::NoFlip ? 'n' : 'f';
  return out;
}

ArmConfiguration configuration_of(const RobotModel& model, const JointVector& q) {
  JointTrig trig;
  KinematicFrames frames;
  compute_joint_trig(model, q, trig);
  forward_kinematics(model, trig, frames);
  // The wrist centre is the origin of frame 4 (= 5 = 6 for a spherical wrist).
  const Vector3 reach = frames.origin[4] - frames.origin[1];
  const double u = reach.dot(frames.rotation[1].col(0));
  const double theta3 = q[2] + model.link(2).offset_rad;
  const double bend = std::sin(theta3 + std::atan2(model.link(3).d_m, model.link(2).a_m));
  const double theta5 = q[4] + model.link(4).offset_rad;
  ArmConfiguration c;
  c.arm = u >= 0 ? ArmConfiguration::Arm::Right : ArmConfiguration::Arm::Left;
  c.elbow = bend * (u >= 0 ? 1.0 : -1.0) < 0 ? ArmConfiguration::Elbow::Up
                                             : ArmConfiguration::Elbow::Down;
  c.wrist = std::sin(theta5) >= 0 ? ArmConfiguration::Wrist::NoFlip : ArmConfiguration::Wrist::Flip;
  return c;
}

JointVector inverse_kinematics(const RobotModel& model, const Matrix4& pose,
                               const ArmConfiguration& configuration) {
  require_puma_structure(model);
  for (int i = 0; i < 16; ++i) {
    if (!std::isfinite(pose.data()[i])) {
      throw InputError("pose", "a finite homogeneous transform", "a non-finite entry");
    }
  }
  // Frame 6 from the end-effector frame: T6 = T * tool^-1.
  const Matrix4& tool = model.tool();
  const Matrix3 tool_rotation = tool.topLeftCorner<3, 3>();
  const Matrix3 rotation_6 = pose.topLeftCorner<3, 3>() * tool_rotation.transpose();
  const Vector3 position_6 = pose.block<3, 1>(0, 3) - rotation_6 * tool.block<3, 1>(0, 3);

  const double d1 = model.link(0).d_m;
  const double a2 = model.link(1).a_m;
  const double a3 = model.link(2).a_m;
  const double d3 = model.link(2).d_m;
  const double d4 = model.link(3).d_m;
  const double d6 = model.link(5).d_m;
  const Vector3 wrist = position_6 - d6 * rotation_6.col(2);
  const bool right = configuration.arm == ArmConfiguration::Arm::Right;

  std::array<double, kJointCount> theta{};
  // Joint 1: the shoulder offset d3 keeps the arm plane at distance d3 from the base z axis.
  const double radius = std::hypot(wrist.x(), wrist.y());
  if (radius < std::abs(d3) || radius == 0.0) {
    throw InputError("pose",
                     fmt::format("a wrist centre at least |d3| = {} m from the base z "
                                 "axis",
                                 std::abs(d3)),
                     describe_pose(pose.block<3, 1>(0, 3)));
  }
  const double gamma = std::asin(d3 / radius);
  const double beta = std::atan2(wrist.y(), wrist.x());
  theta[0] = right ? beta + gamma : beta + kPi - gamma;

  // Joints 2 and 3: a planar two-link problem (upper arm a2, forearm L) in the arm plane.
  const double c1 = std::cos(theta[0]);
  const double s1 = std::sin(theta[0]);
  const double u = wrist.x() * c1 + wrist.y() * s1;
  const double v = wrist.z() - d1;
  const double forearm = std::hypot(a3, d4);
  double cos_bend = (u * u + v * v - a2 * a2 - forearm * forearm) / (2 * a2 * forearm);
  if (std::abs(cos_bend) > 1 + 1e-12) {
    throw InputError("pose", "a wrist centre within reach of the upper arm and forearm",
                     fmt::format("{} (wrist centre {:.4g} m from the shoulder; reach {:.4g} to "
                                 "{:.4g} m)",
                                 describe_pose(pose.block<3, 1>(0, 3)), std::hypot(u, v),
                                 std::abs(a2 - forearm), a2 + forearm));
  }
  cos_bend = std::clamp(cos_bend, -1.0, 1.0);
  const double side = u >= 0 ? 1.0 : -1.0;
  const double up = configuration.elbow == ArmConfiguration::Elbow::Up ? 1.0 : -1.0;
  const double sin_bend = -up * side * std::sqrt(1 - cos_bend * cos_bend);
  const double bend = std::atan2(sin_bend, cos_bend);
  theta[2] = bend - std::atan2(d4, a3);
  theta[1] = std::atan2(v, u) - std::atan2(forearm * sin_bend, a2 + forearm * cos_bend);

  // Wrist: R_36 = R_03^T R_06; for alpha4 = pi/2, alpha5 = -pi/2 its third column is
  // (-c4 s5, -s4 s5, c5).
  JointVector q = JointVector::Zero();
  for (std::size_t j = 0; j < 3; ++j) q[static_cast<Eigen::Index>(j)] = theta[j];
  JointTrig trig;
  KinematicFrames frames;
  const auto set_q = [&](std::size_t count) {
    for (std::size_t j = 0; j < count; ++j) {
      q[static_cast<Eigen::Index>(j)] = theta[j] - model.link(j).offset_rad;
    }
    compute_joint_trig(model, q, trig);
    forward_kinematics(model, trig, frames);
  };
  set_q(3);
  const Matrix3 r36 = frames.rotation[3].transpose() * rotation_6;
  const double s5_abs = std::hypot(r36(0, 2), r36(1, 2));
  const bool flip = configuration.wrist == ArmConfiguration::Wrist::Flip;
  if (s5_abs < 1e-12) {
    theta[3] = 0.0;  // wrist singularity: only theta4 + theta6 is determined
  } else {
    theta[3] = flip ? std::atan2(r36(1, 2), r36(0, 2)) : std::atan2(-r36(1, 2), -r36(0, 2));
  }
  theta[4] = (flip ? -1.0 : 1.0) * std::atan2(s5_abs, r36(2, 2));
  set_q(5);
  const Matrix3 r56 = frames.rotation[5].transpose() * rotation_6;  // = Rz(theta6)
  theta[5] = std::atan2(r56(1, 0), r56(0, 0));
  for (std::size_t j = 0; j < kJointCount; ++j) {
    q[static_cast<Eigen::Index>(j)] = wrap_angle(theta[j] - model.link(j).offset_rad);
  }

  // The closed form is exact; a residual here means the structure checks above missed a case.
  compute_joint_trig(model, q, trig);
  forward_kinematics(model, trig, frames);
  const double residual = (frames.ee_position - pose.block<3, 1>(0, 3)).norm() +
                          (frames.ee_rotation - pose.topLeftCorner<3, 3>()).norm();
  if (!(residual < 1e-9)) {
    throw InputError("pose", "a pose with an orthonormal rotation that the arm can reach",
                     fmt::format("{} (closed-form residual {:.3g})",
                                 describe_pose(pose.block<3, 1>(0, 3)), residual));
  }
  return q;
}

}  // namespace vssga::sim
