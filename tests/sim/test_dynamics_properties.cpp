// Identities between the kernels on random states: each a cross-check that does not trust
// any single implementation.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <bit>
#include <cstdint>

#include "test_support.hpp"
#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

using namespace vssga;
using sim::JointVector;
using sim::Matrix6;
constexpr int kStates = 200;

struct State {
  JointVector q, qd, qdd;
};

State random_state(test::TestRng& rng) {
  return {rng.within_limits(sim::puma560()), rng.joint_vector(-2, 2), rng.joint_vector(-5, 5)};
}

sim::KinematicFrames frames_at(const JointVector& q) {
  sim::JointTrig trig;
  sim::KinematicFrames frames;
  sim::compute_joint_trig(sim::puma560(), q, trig);
  sim::forward_kinematics(sim::puma560(), trig, frames);
  return frames;
}

Matrix6 jacobian_at(const JointVector& q) {
  Matrix6 jacobian;
  sim::geometric_jacobian(frames_at(q), jacobian);
  return jacobian;
}

}  // namespace

TEST_CASE("properties: M(q) is symmetric positive definite") {
  test::TestRng rng(11);
  sim::DynamicsWorkspace ws;
  for (int k = 0; k < kStates; ++k) {
    const State s = random_state(rng);
    for (const bool armature : {false, true}) {
      const Matrix6 mass = sim::mass_matrix(sim::puma560(), s.q, armature, ws);
      CHECK((mass - mass.transpose()).cwiseAbs().maxCoeff() == 0.0);
      const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(mass);
      CHECK(eigen.eigenvalues().minCoeff() > 0.0);
    }
  }
}

TEST_CASE("properties: RNE(q, qd, qdd) = M(q) qdd + h(q, qd)") {
  test::TestRng rng(12);
  sim::DynamicsWorkspace ws;
  const sim::DynamicsOptions no_friction{true, true, sim::FrictionMode::None};
  for (int k = 0; k < kStates; ++k) {
    const State s = random_state(rng);
    const JointVector rne =
        sim::inverse_dynamics(sim::puma560(), s.q, s.qd, s.qdd, no_friction, ws);
    const JointVector composed = sim::mass_matrix(sim::puma560(), s.q, true, ws) * s.qdd +
                                 sim::bias_torque(sim::puma560(), s.q, s.qd, ws);
    test::check_close(rne, composed, 1e-10, "RNE vs M qdd + h");
  }
}

TEST_CASE("properties: FD(ID(qdd)) = qdd to 1e-10, with and without friction") {
  test::TestRng rng(13);
  sim::DynamicsWorkspace ws;
  for (const auto mode :
       {sim::FrictionMode::Full, sim::FrictionMode::Viscous, sim::FrictionMode::None}) {
    const sim::DynamicsOptions options{true, true, mode};
    for (int k = 0; k < kStates; ++k) {
      const State s = random_state(rng);
      const JointVector tau = sim::inverse_dynamics(sim::puma560(), s.q, s.qd, s.qdd, options, ws);
      const JointVector qdd = sim::forward_dynamics(sim::puma560(), s.q, s.qd, tau, options, ws);
      test::check_close(qdd, s.qdd, 1e-10, "FD(ID(qdd))");
    }
  }
}

TEST_CASE("properties: the Jacobian equals central finite differences of FK") {
  test::TestRng rng(14);
  constexpr double h = 1e-6;
  for (int k = 0; k < kStates; ++k) {
    const JointVector q = rng.within_limits(sim::puma560());
    const Matrix6 jacobian = jacobian_at(q);
    Matrix6 numeric;
    for (int j = 0; j < 6; ++j) {
      JointVector plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      const sim::KinematicFrames fp = frames_at(plus), fm = frames_at(minus);
      numeric.block<3, 1>(0, j) = (fp.ee_position - fm.ee_position) / (2 * h);
      // Angular velocity from dR/dq R^T (skew-symmetric to first order).
      const sim::Matrix3 skew =
          (fp.ee_rotation - fm.ee_rotation) / (2 * h) * frames_at(q).ee_rotation.transpose();
      numeric.block<3, 1>(3, j) = sim::Vector3(skew(2, 1), skew(0, 2), skew(1, 0));
    }
    test::check_close(jacobian, numeric, 1e-7, "J vs finite differences");
  }
}

TEST_CASE("properties: J'(q, qd) qd equals the finite difference of J along qd") {
  test::TestRng rng(15);
  constexpr double h = 1e-6;
  for (int k = 0; k < kStates; ++k) {
    const JointVector q = rng.within_limits(sim::puma560());
    const JointVector qd = rng.joint_vector(-2, 2);
    const Matrix6 jdot = (jacobian_at(q + h * qd) - jacobian_at(q - h * qd)) / (2 * h);
    test::check_close(sim::jacobian_dot_times_qd(frames_at(q), qd), JointVector(jdot * qd), 1e-7,
                      "J'qd vs finite differences");
  }
}

TEST_CASE("properties: end_effector_velocity equals J qd") {
  test::TestRng rng(16);
  for (int k = 0; k < kStates; ++k) {
    const JointVector q = rng.within_limits(sim::puma560());
    const JointVector qd = rng.joint_vector(-2, 2);
    test::check_close(sim::end_effector_velocity(frames_at(q), qd),
                      JointVector(jacobian_at(q) * qd), 1e-14, "v vs J qd");
  }
}

TEST_CASE("properties: friction opposes motion and is zero at rest") {
  test::TestRng rng(17);
  const sim::RobotModel& model = sim::puma560();
  for (const auto mode : {sim::FrictionMode::Full, sim::FrictionMode::Viscous}) {
    CHECK(sim::friction_torque(model, JointVector::Zero(), mode) == JointVector::Zero());
    for (int k = 0; k < kStates; ++k) {
      const JointVector qd = rng.joint_vector(-2, 2);
      const JointVector friction = sim::friction_torque(model, qd, mode);
      for (int j = 0; j < 6; ++j) {
        INFO("joint " << j << " qd " << qd[j] << " friction " << friction[j]);
        CHECK(friction[j] * qd[j] > 0.0);  // the actuator must push along the motion
      }
    }
  }
  CHECK(sim::friction_torque(model, JointVector::Constant(1.0), sim::FrictionMode::None) ==
        JointVector::Zero());
}

TEST_CASE("properties: Coulomb friction at exactly zero velocity of one joint is exactly zero") {
  JointVector qd = JointVector::Constant(0.5);
  qd[2] = 0.0;
  const JointVector friction = sim::friction_torque(sim::puma560(), qd, sim::FrictionMode::Full);
  CHECK(friction[2] == 0.0);
  CHECK(friction[1] == doctest::Approx(9.49687 * 0.5 + 13.5847).epsilon(1e-5));
}

TEST_CASE("properties: a dirty reused workspace gives the same results") {
  test::TestRng rng(18);
  const State a = random_state(rng), b = random_state(rng);
  const sim::DynamicsOptions options{};
  sim::DynamicsWorkspace fresh, reused;
  (void)sim::forward_dynamics(sim::puma560(), b.q, b.qd, b.qdd, options, reused);
  CHECK(sim::forward_dynamics(sim::puma560(), a.q, a.qd, a.qdd, options, fresh) ==
        sim::forward_dynamics(sim::puma560(), a.q, a.qd, a.qdd, options, reused));
}

TEST_CASE(
    "properties: forward dynamics from frames computed beforehand (the controller's, in the "
    "closed loop) equals forward dynamics from q bit for bit") {
  test::TestRng rng(19);
  const sim::RobotModel plant = sim::puma560();
  // The controller's model: other masses and inertias, the same kinematics.
  const sim::RobotModel controller = plant.with_model_error(1.1, 0.9, 0.5);
  for (int i = 0; i < 200; ++i) {
    CAPTURE(i);
    const State s = random_state(rng);
    sim::DynamicsWorkspace from_q, from_frames, controller_ws;
    sim::compute_joint_trig(controller, s.q, controller_ws.trig);
    sim::forward_kinematics(controller, controller_ws.trig, controller_ws.frames);
    for (const sim::FrictionMode friction :
         {sim::FrictionMode::Full, sim::FrictionMode::Viscous, sim::FrictionMode::None}) {
      const sim::DynamicsOptions options{true, true, friction};
      const JointVector reference = sim::forward_dynamics(plant, s.q, s.qd, s.qdd, options, from_q);
      const JointVector reused = sim::forward_dynamics_from_frames(
          plant, controller_ws.frames, s.qd, s.qdd, options, from_frames);
      for (int j = 0; j < 6; ++j) {
        CHECK(std::bit_cast<std::uint64_t>(reused[j]) ==
              std::bit_cast<std::uint64_t>(reference[j]));
      }
    }
  }
}
