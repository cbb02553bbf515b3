// Every quantity of tests/data/puma560_dynamics.json (KDL, an independent library)
// reproduced to 1e-9, absolute or relative where larger.
#include <doctest/doctest.h>

#include "test_support.hpp"
#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

using namespace vssga;
using nlohmann::json;
constexpr double kTolerance = 1e-9;

template <int R, int C>
Eigen::Matrix<double, R, C> from_json(const json& value) {
  Eigen::Matrix<double, R, C> out;
  if constexpr (C == 1) {
    REQUIRE(value.size() == static_cast<std::size_t>(R));
    for (int r = 0; r < R; ++r) out(r, 0) = value[r].get<double>();
  } else {
    REQUIRE(value.size() == static_cast<std::size_t>(R));
    for (int r = 0; r < R; ++r) {
      REQUIRE(value[r].size() == static_cast<std::size_t>(C));
      for (int c = 0; c < C; ++c) out(r, c) = value[r][c].get<double>();
    }
  }
  return out;
}

const json& reference() {
  static const json doc =
      json::parse(test::read_text_file(test::reference_path("puma560_dynamics.json")));
  return doc;
}

void check_state(const json& state, const std::string& label) {
  const sim::RobotModel& model = sim::puma560();
  sim::DynamicsWorkspace ws;
  const auto q = from_json<6, 1>(state["q"]);
  const auto qd = from_json<6, 1>(state["qd"]);
  const auto qdd = from_json<6, 1>(state["qdd"]);

  const sim::DynamicsOptions rigid{true, false, sim::FrictionMode::None};
  const sim::DynamicsOptions full{};
  test::check_close(sim::inverse_dynamics(model, q, qd, qdd, rigid, ws),
                    from_json<6, 1>(state["tau_rigid"]), kTolerance, label + " tau_rigid");
  test::check_close(sim::inverse_dynamics(model, q, qd, qdd, full, ws),
                    from_json<6, 1>(state["tau_full"]), kTolerance, label + " tau_full");
  test::check_close(sim::friction_torque(model, qd, sim::FrictionMode::Full),
                    from_json<6, 1>(state["friction"]), kTolerance, label + " friction");
  test::check_close(sim::JointVector(model.armature_kgm2().cwiseProduct(qdd)),
                    from_json<6, 1>(state["rotor_torque"]), kTolerance, label + " rotor");
  test::check_close(sim::mass_matrix(model, q, false, ws), from_json<6, 6>(state["M"]), kTolerance,
                    label + " M");
  test::check_close(sim::mass_matrix(model, q, true, ws), from_json<6, 6>(state["M_full"]),
                    kTolerance, label + " M_full");
  test::check_close(sim::coriolis_torque(model, q, qd, ws), from_json<6, 1>(state["coriolis"]),
                    kTolerance, label + " coriolis");
  test::check_close(sim::gravity_torque(model, q, ws), from_json<6, 1>(state["gravity"]),
                    kTolerance, label + " gravity");

  sim::compute_joint_trig(model, q, ws.trig);
  sim::forward_kinematics(model, ws.trig, ws.frames);
  test::check_close(sim::end_effector_pose(ws.frames), from_json<4, 4>(state["pose"]), kTolerance,
                    label + " pose");
  sim::Matrix6 jacobian;
  sim::geometric_jacobian(ws.frames, jacobian);
  test::check_close(jacobian, from_json<6, 6>(state["jacobian"]), kTolerance, label + " jacobian");
  test::check_close(sim::jacobian_dot_times_qd(ws.frames, qd), from_json<6, 1>(state["jdot_qd"]),
                    kTolerance, label + " jdot_qd");
}

}  // namespace

TEST_CASE("reference: named poses match KDL to 1e-9") {
  const json& poses = reference()["named_poses"];
  REQUIRE(poses.size() >= 4);
  for (const json& pose : poses) check_state(pose, pose["name"].get<std::string>());
}

TEST_CASE("reference: 40 random states match KDL to 1e-9") {
  const json& states = reference()["states"];
  REQUIRE(states.size() == 40);
  for (std::size_t i = 0; i < states.size(); ++i) {
    check_state(states[i], "state " + std::to_string(i));
  }
}
