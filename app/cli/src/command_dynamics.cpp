#include "vssga/app/cli/command_dynamics.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "vssga/app/cli/cli_values.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/state_dynamics.hpp"

namespace vssga::app {
namespace {

struct DynamicsArguments {
  std::string q, pose, qd, qdd, robot;
  bool no_friction = false;
  bool no_motor = false;
};

template <typename Matrix>
nlohmann::json to_json(const Matrix& m) {
  if (m.cols() == 1) {
    nlohmann::json out = nlohmann::json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(m(r, 0));
    return out;
  }
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

void run_dynamics(const DynamicsArguments& args) {
  const sim::RobotModel model = load_robot(args.robot);
  sim::JointVector q;
  if (!args.pose.empty()) {
    const auto named = sim::puma560_named_pose(args.pose);
    if (!named) {
      throw core::InputError("--pose", fmt::format("one of {}", sim::puma560_pose_names()),
                             fmt::format("\"{}\"", args.pose));
    }
    q = *named;
  } else {
    q = parse_joint_vector(args.q, "--q");
  }
  const sim::JointVector qd =
      args.qd.empty() ? sim::JointVector::Zero() : parse_joint_vector(args.qd, "--qd");
  const sim::JointVector qdd =
      args.qdd.empty() ? sim::JointVector::Zero() : parse_joint_vector(args.qdd, "--qdd");

  const sim::DynamicsOptions options{
      true, !args.no_motor, args.no_friction ? sim::FrictionMode::None : sim::FrictionMode::Full};
  const sim::StateDynamics d = sim::state_dynamics(model, q, qd, qdd, options);
  const std::vector<std::string_view> overflowed = sim::non_finite_fields(d);
  if (!overflowed.empty()) {
    // JSON has no inf and would print null: refuse the state instead of printing a result that
    // is not one, naming what was given (the state and the robot file).
    std::string inputs = args.pose.empty() ? "--q" : "--pose " + args.pose;
    if (!args.qd.empty()) inputs += ", --qd";
    if (!args.qdd.empty()) inputs += ", --qdd";
    if (!args.robot.empty()) inputs += ", --robot " + args.robot;
    throw core::InputError(
        inputs, "a state and robot whose dynamics are finite in double precision",
        fmt::format("a non-finite {} (the values overflow)", fmt::join(overflowed, ", ")));
  }
  nlohmann::json out;
  sim::for_each_field(d, [&](std::string_view name, const auto& value) {
    out[std::string(name)] = to_json(value);
  });
  std::cout << out.dump(2) << '\n';
}

}  // namespace

void register_dynamics_command(CLI::App& app) {
  auto args = std::make_shared<DynamicsArguments>();
  CLI::App* cmd = app.add_subcommand(
      "dynamics",
      "Print tau, M, gravity, coriolis (C(q,qd) qd), friction, pose, jacobian and jdot_qd at a "
      "state as one JSON object (tau = M qdd + coriolis + gravity + friction)");
  auto* q = cmd->add_option("--q", args->q, "joint angles q1..q6 [rad], comma-separated");
  auto* pose = cmd->add_option(
      "--pose", args->pose,
      fmt::format("a named PUMA 560 pose instead of --q: {}", sim::puma560_pose_names()));
  q->excludes(pose);
  pose->excludes(q);
  cmd->add_option("--qd", args->qd, "joint velocities [rad/s] (default zeros)");
  cmd->add_option("--qdd", args->qdd, "joint accelerations [rad/s^2] (default zeros)");
  cmd->add_flag("--no-friction", args->no_friction, "drop the friction torque from tau");
  cmd->add_flag("--no-motor", args->no_motor, "drop the motor armature Jm G^2 from M and tau");
  cmd->add_option("--robot", args->robot, "robot file (JSON, schema of puma560.json)");
  cmd->callback([args] {
    if (args->q.empty() && args->pose.empty()) {
      throw core::InputError("--q", "6 comma-separated joint angles (or --pose NAME)", "nothing");
    }
    run_dynamics(*args);
  });
}

}  // namespace vssga::app
