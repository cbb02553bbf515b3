#include <string_view>

#include "fuzz_targets.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/inverse_kinematics.hpp"
#include "vssga/sim/robot_json.hpp"

namespace vssga::fuzz {

int robot_file(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const sim::RobotModel model = sim::robot_model_from_json(text);
    // A model that validates must be safe to compute with (results may overflow to inf: a
    // value, not undefined behaviour).
    sim::DynamicsWorkspace ws;
    const sim::JointVector q = (sim::JointVector() << 0.1, -0.7, 0.4, 0.2, 0.9, -0.3).finished();
    const sim::JointVector qd = sim::JointVector::Constant(0.5);
    (void)sim::inverse_dynamics(model, q, qd, qd, {}, ws);
    (void)sim::forward_dynamics(model, q, qd, sim::JointVector::Zero(), {}, ws);
    (void)sim::mass_matrix(model, q, true, ws);
    sim::compute_joint_trig(model, q, ws.trig);
    sim::forward_kinematics(model, ws.trig, ws.frames);
    const sim::Matrix4 pose = sim::end_effector_pose(ws.frames);
    (void)sim::inverse_kinematics(model, pose, sim::ArmConfiguration{});
  } catch (const core::InputError&) {
    return 0;
  } catch (const std::exception& e) {
    fail("robot_file", e.what());
  }
  return 0;
}

}  // namespace vssga::fuzz
