#include "vssga/sim/puma560.hpp"

#include <numbers>

namespace vssga::sim {
namespace {

// Principal moments only: every product of inertia of this model is zero.
LinkParameters link(double a, double alpha, double d, double mass, Vector3 com, Vector3 inertia,
                    double jm, double gear, double viscous, double coulomb_pos, double coulomb_neg,
                    double q_min, double q_max) {
  LinkParameters p;
  p.a_m = a;
  p.alpha_rad = alpha;
  p.d_m = d;
  p.mass_kg = mass;
  p.com_m = com;
  p.inertia_kgm2 = inertia.asDiagonal();
  p.motor_inertia_kgm2 = jm;
  p.gear_ratio = gear;
  p.viscous_friction_nms = viscous;
  p.coulomb_positive_nm = coulomb_pos;
  p.coulomb_negative_nm = coulomb_neg;
  p.q_min_rad = q_min;
  p.q_max_rad = q_max;
  return p;
}

RobotModel make_puma560() {
  constexpr double kHalfPi = std::numbers::pi / 2;
  // Columns: a, alpha, d, m, r, (Ixx, Iyy, Izz), Jm, G, B, Tc+, Tc-, qlim (from puma560.json).
  const std::array<LinkParameters, kJointCount> links = {
      link(0.0, kHalfPi, 0.0, 0.0, {0, 0, 0}, {0, 0.35, 0}, 200e-6, -62.6111, 1.48e-3, 0.395,
           -0.435, -2.792526803190927, 2.792526803190927),
      link(0.4318, 0.0, 0.0, 17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539}, 200e-6, 107.815,
           0.817e-3, 0.126, -0.071, -0.7853981633974483, 3.9269908169872414),
      link(0.0203, -kHalfPi, 0.15005, 4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125},
           200e-6, -53.7063, 1.38e-3, 0.132, -0.105, -3.9269908169872414, 0.7853981633974483),
      link(0.0, kHalfPi, 0.4318, 0.82, {0, 0.019, 0}, {1.8e-3, 1.3e-3, 1.8e-3}, 33e-6, 76.0364,
           71.2e-6, 11.2e-3, -16.9e-3, -1.9198621771937625, 2.9670597283903604),
      link(0.0, -kHalfPi, 0.0, 0.34, {0, 0, 0}, {0.3e-3, 0.4e-3, 0.3e-3}, 33e-6, 71.923, 82.6e-6,
           9.26e-3, -14.5e-3, -1.7453292519943295, 1.7453292519943295),
      link(0.0, 0.0, 0.0, 0.09, {0, 0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3}, 33e-6, 76.686, 36.7e-6,
           3.96e-3, -10.5e-3, -4.642575810304916, 4.642575810304916),
  };
  return RobotModel("PUMA 560 (Corke mdl_puma560, standard DH)", links, Vector3(0, 0, -9.81));
}

}  // namespace

const RobotModel& puma560() {
  static const RobotModel model = make_puma560();
  return model;
}

std::optional<JointVector> puma560_named_pose(std::string_view name) {
  constexpr double kPi = std::numbers::pi;
  JointVector q;
  if (name == "qz") {
    q << 0, 0, 0, 0, 0, 0;
  } else if (name == "qr") {
    q << 0, kPi / 2, -kPi / 2, 0, 0, 0;
  } else if (name == "qs") {
    q << 0, 0, -kPi / 2, 0, 0, 0;
  } else if (name == "qn") {
    q << 0, kPi / 4, kPi, 0, kPi / 4, 0;
  } else if (name == "qn_unittest") {
    q << 0, kPi / 4, -kPi, 1, kPi / 4, 0;
  } else {
    return std::nullopt;
  }
  return q;
}

std::string_view puma560_pose_names() {
  return "qz, qr, qs, qn, qn_unittest";
}

}  // namespace vssga::sim
