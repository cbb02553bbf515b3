// sim::state_dynamics, the one function behind `vssga dynamics` and `vssga.dynamics`: its fields
// are the kernels' values at the state, they add up to tau, and overflow is named per field.
#include <doctest/doctest.h>

#include <limits>

#include "test_support.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/state_dynamics.hpp"

namespace {

using namespace vssga;
using sim::JointVector;

}  // namespace

TEST_CASE("state_dynamics: the kernels' values, and tau = M qdd + coriolis + gravity + friction") {
  test::TestRng rng(20261216);
  const sim::RobotModel& model = sim::puma560();
  for (int k = 0; k < 50; ++k) {
    const JointVector q = rng.within_limits(model);
    const JointVector qd = rng.joint_vector(-2, 2);
    const JointVector qdd = rng.joint_vector(-5, 5);
    const sim::DynamicsOptions options{};
    const sim::StateDynamics d = sim::state_dynamics(model, q, qd, qdd, options);
    sim::DynamicsWorkspace ws;
    CHECK(d.tau == sim::inverse_dynamics(model, q, qd, qdd, options, ws));
    CHECK(d.mass == sim::mass_matrix(model, q, true, ws));
    CHECK(d.gravity == sim::gravity_torque(model, q, ws));
    CHECK(d.coriolis == sim::coriolis_torque(model, q, qd, ws));
    CHECK(d.friction == sim::friction_torque(model, qd, sim::FrictionMode::Full));
    sim::compute_joint_trig(model, q, ws.trig);
    sim::forward_kinematics(model, ws.trig, ws.frames);
    CHECK(d.pose == sim::end_effector_pose(ws.frames));
    CHECK(d.jdot_qd == sim::jacobian_dot_times_qd(ws.frames, qd));
    const JointVector sum = d.mass * qdd + d.coriolis + d.gravity + d.friction;
    CHECK((sum - d.tau).cwiseAbs().maxCoeff() <= 1e-9 * (1 + d.tau.cwiseAbs().maxCoeff()));
    CHECK(sim::non_finite_fields(d).empty());
  }
}

TEST_CASE("state_dynamics: options switch friction and the armature off") {
  const JointVector q = sim::puma560_named_pose("qn").value();
  const JointVector qd = JointVector::Constant(0.5);
  const sim::StateDynamics with = sim::state_dynamics(sim::puma560(), q, qd, qd, {});
  const sim::StateDynamics without =
      sim::state_dynamics(sim::puma560(), q, qd, qd, {true, false, sim::FrictionMode::None});
  CHECK(without.friction == JointVector::Zero());
  CHECK(with.friction != JointVector::Zero());
  // (M + a) - M equals a up to the rounding of the sum.
  const JointVector armature = (with.mass - without.mass).diagonal();
  CHECK((armature - sim::puma560().armature_kgm2()).cwiseAbs().maxCoeff() <= 1e-14);
  CHECK((with.mass - without.mass - Eigen::Matrix<double, 6, 6>(armature.asDiagonal()))
            .cwiseAbs()
            .maxCoeff() <= 1e-14);
}

TEST_CASE("state_dynamics: every overflowing field is named, in print order") {
  JointVector qd = JointVector::Zero();
  qd[0] = 1e200;  // squares to inf in the velocity products
  const sim::StateDynamics d =
      sim::state_dynamics(sim::puma560(), JointVector::Zero(), qd, JointVector::Zero(), {});
  const std::vector<std::string_view> names = sim::non_finite_fields(d);
  REQUIRE(names.size() == 3);
  CHECK(names[0] == "tau");
  CHECK(names[1] == "coriolis");
  CHECK(names[2] == "jdot_qd");
  sim::StateDynamics nan_pose = d;
  nan_pose.tau.setZero();
  nan_pose.coriolis.setZero();
  nan_pose.jdot_qd.setZero();
  nan_pose.pose(2, 3) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(sim::non_finite_fields(nan_pose).size() == 1);
  CHECK(sim::non_finite_fields(nan_pose)[0] == "pose");
}
