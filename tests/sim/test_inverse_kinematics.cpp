// Inverse kinematics: IK(FK(q)) = q in the configuration of q, every configuration reaches the
// pose it is asked for, and unreachable poses get a clear error.
#include <doctest/doctest.h>

#include <numbers>

#include "test_support.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/inverse_kinematics.hpp"
#include "vssga/sim/kinematics.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

using namespace vssga;
using sim::JointVector;
constexpr double kPi = std::numbers::pi;

sim::KinematicFrames frames_at(const JointVector& q) {
  sim::JointTrig trig;
  sim::KinematicFrames frames;
  sim::compute_joint_trig(sim::puma560(), q, trig);
  sim::forward_kinematics(sim::puma560(), trig, frames);
  return frames;
}

double angle_difference(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * kPi));
}

/// A state well away from the shoulder, elbow and wrist singularities, where the configuration
/// is well defined.
bool well_conditioned(const JointVector& q) {
  const auto& model = sim::puma560();
  const sim::KinematicFrames f = frames_at(q);
  const double u = (f.origin[4] - f.origin[1]).dot(f.rotation[1].col(0));
  const double bend = std::sin(q[2] + std::atan2(model.link(3).d_m, model.link(2).a_m));
  return std::abs(u) > 0.05 && std::abs(bend) > 0.05 && std::abs(std::sin(q[4])) > 0.05;
}

}  // namespace

TEST_CASE("IK: IK(FK(q)) = q in the configuration of q") {
  test::TestRng rng(21);
  int tested = 0;
  for (int k = 0; k < 2000 && tested < 300; ++k) {
    const JointVector q = rng.within_limits(sim::puma560());
    if (!well_conditioned(q)) continue;
    ++tested;
    const sim::ArmConfiguration configuration = sim::configuration_of(sim::puma560(), q);
    const JointVector solved = sim::inverse_kinematics(
        sim::puma560(), sim::end_effector_pose(frames_at(q)), configuration);
    for (int j = 0; j < 6; ++j) {
      INFO("sample " << k << " joint " << j << " configuration " << sim::to_string(configuration));
      CHECK(angle_difference(solved[j], q[j]) < 1e-9);
    }
  }
  CHECK(tested == 300);
}

TEST_CASE("IK: each of the eight configurations reaches the pose and is the one asked for") {
  JointVector q;
  q << 0.3, 0.8, 2.4, 0.4, 0.9, -0.5;
  const sim::Matrix4 pose = sim::end_effector_pose(frames_at(q));
  for (const char* code : {"run", "ruf", "rdn", "rdf", "lun", "luf", "ldn", "ldf"}) {
    INFO(code);
    const sim::ArmConfiguration configuration = sim::parse_arm_configuration(code, "configuration");
    const JointVector solved = sim::inverse_kinematics(sim::puma560(), pose, configuration);
    CHECK((sim::end_effector_pose(frames_at(solved)) - pose).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(sim::to_string(sim::configuration_of(sim::puma560(), solved)) == code);
  }
}

TEST_CASE("IK: the method's start pose in configuration run gives the published q(0)") {
  sim::Matrix4 pose = sim::Matrix4::Identity();
  pose.topLeftCorner<3, 3>() << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // Ry(pi/2)
  pose.block<3, 1>(0, 3) << 0.28, -0.15, 0.0;
  const JointVector q =
      sim::inverse_kinematics(sim::puma560(), pose, sim::parse_arm_configuration("run", "c"));
  JointVector expected;
  expected << 0.0002, 1.2424, 2.2777, 0.0002, 1.1922, -0.0001;
  // The published values are rounded to 4 decimals.
  for (int j = 0; j < 6; ++j) CHECK(std::abs(q[j] - expected[j]) < 1e-4);
}

TEST_CASE("IK: an unreachable pose is refused with the position") {
  sim::Matrix4 pose = sim::Matrix4::Identity();
  pose.block<3, 1>(0, 3) << 2.0, 0.0, 0.0;
  CHECK_THROWS_WITH_AS(
      (void)sim::inverse_kinematics(sim::puma560(), pose, sim::ArmConfiguration{}),
      doctest::Contains("pose: expected a wrist centre within reach of the upper arm and forearm, "
                        "found position (2, 0, 0) m"),
      core::InputError);
  pose.block<3, 1>(0, 3) << 0.05, 0.0, 0.3;
  CHECK_THROWS_WITH_AS((void)sim::inverse_kinematics(sim::puma560(), pose, sim::ArmConfiguration{}),
                       doctest::Contains("from the base z axis"), core::InputError);
}

TEST_CASE("IK: configuration codes are parsed strictly") {
  CHECK(sim::to_string(sim::parse_arm_configuration("ldf", "x")) == "ldf");
  CHECK_THROWS_WITH_AS((void)sim::parse_arm_configuration("up", "initial_configuration"),
                       "initial_configuration: expected a configuration code of three letters "
                       "r|l, u|d, n|f (e.g. \"run\"), found \"up\"",
                       core::InputError);
}
