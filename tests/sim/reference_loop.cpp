#include "reference_loop.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#include "vssga/sim/controller.hpp"
#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/kinematics.hpp"

namespace vssga::test {
namespace {

using sim::JointVector;

/// The largest excursion of q beyond a joint limit, angles compared modulo 2 pi.
double joint_limit_excursion(const sim::RobotModel& plant, const JointVector& q) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  double worst = 0;
  for (std::size_t j = 0; j < sim::kJointCount; ++j) {
    const sim::LinkParameters& link = plant.link(j);
    const double value = q[static_cast<Eigen::Index>(j)];
    double best = INFINITY;
    for (int turns = -2; turns <= 2; ++turns) {
      const double shifted = value + turns * kTwoPi;
      best = std::min(best, std::max({link.q_min_rad - shifted, shifted - link.q_max_rad, 0.0}));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

/// One servo period of the plant under the held torque `tau`.
void integrate(const sim::Simulator& simulator, JointVector& q, JointVector& qd,
               const JointVector& tau, const sim::KinematicFrames* frames_at_q,
               sim::DynamicsWorkspace& ws) {
  const sim::SimulationConfig& config = simulator.config();
  const sim::RobotModel& plant = simulator.plant();
  const sim::DynamicsOptions options{true, true, config.plant_friction};
  const double h = config.servo_period_s / config.substeps;
  for (int sub = 0; sub < config.substeps; ++sub) {
    const auto at_start = [&] {
      return sub == 0 && frames_at_q != nullptr
                 ? sim::forward_dynamics_from_frames(plant, *frames_at_q, qd, tau, options, ws)
                 : sim::forward_dynamics(plant, q, qd, tau, options, ws);
    };
    if (config.integrator == sim::Integrator::SemiImplicitEuler) {
      const JointVector qdd = at_start();
      qd += h * qdd;
      q += h * qd;
      continue;
    }
    const JointVector a1 = at_start();
    const JointVector v2 = qd + (h / 2) * a1;
    const JointVector a2 = sim::forward_dynamics(plant, q + (h / 2) * qd, v2, tau, options, ws);
    const JointVector v3 = qd + (h / 2) * a2;
    const JointVector a3 = sim::forward_dynamics(plant, q + (h / 2) * v2, v3, tau, options, ws);
    const JointVector v4 = qd + h * a3;
    const JointVector a4 = sim::forward_dynamics(plant, q + h * v3, v4, tau, options, ws);
    q += (h / 6) * (qd + 2 * v2 + 2 * v3 + v4);
    qd += (h / 6) * (a1 + 2 * a2 + 2 * a3 + a4);
  }
}

/// Whether the plant's kinematics are the controller model's, bit for bit (then the
/// controller's frames of q serve the plant's first forward dynamics, as in the kernels).
bool same_kinematics(const sim::RobotModel& a, const sim::RobotModel& b) {
  for (std::size_t j = 0; j < sim::kJointCount; ++j) {
    const sim::LinkParameters &x = a.link(j), &y = b.link(j);
    if (std::bit_cast<std::uint64_t>(x.a_m) != std::bit_cast<std::uint64_t>(y.a_m) ||
        std::bit_cast<std::uint64_t>(x.d_m) != std::bit_cast<std::uint64_t>(y.d_m) ||
        std::bit_cast<std::uint64_t>(x.offset_rad) != std::bit_cast<std::uint64_t>(y.offset_rad) ||
        std::bit_cast<std::uint64_t>(a.cos_alpha(j)) !=
            std::bit_cast<std::uint64_t>(b.cos_alpha(j)) ||
        std::bit_cast<std::uint64_t>(a.sin_alpha(j)) !=
            std::bit_cast<std::uint64_t>(b.sin_alpha(j))) {
      return false;
    }
  }
  return a.has_tool() == b.has_tool() &&
         std::memcmp(a.tool().data(), b.tool().data(), 16 * sizeof(double)) == 0;
}

}  // namespace

sim::SimulationOutcome reference_run(const sim::Simulator& simulator,
                                     const sim::RobotModel& controller_model,
                                     const sim::Gains& gains, sim::TraceSink* trace) {
  const sim::SimulationConfig& config = simulator.config();
  const sim::RobotModel& plant = simulator.plant();
  const sim::ResolvedAccelerationController controller(controller_model,
                                                       config.max_condition_number);
  const bool shared = same_kinematics(plant, controller_model);
  sim::ControllerWorkspace controller_ws;
  sim::DynamicsWorkspace plant_ws;
  sim::SimulationOutcome out;
  JointVector q = simulator.initial_q();
  JointVector qd = JointVector::Zero();
  const double period = config.servo_period_s;
  const std::size_t steps_per_sample = static_cast<std::size_t>(
      std::lround(simulator.trajectory().config().sample_period_s / period));
  double error_sum = 0, square_sum = 0;
  out.max_joint_limit_excursion_rad = joint_limit_excursion(plant, q);
  const auto stop = [&](sim::DivergenceReason reason, double t) {
    out.diverged = true;
    out.reason = reason;
    out.stop_time_s = t;
  };
  if (trace != nullptr) {
    const sim::Vector3 start = simulator.desired_at_step(0).position_m;
    trace->record({0.0, start, start, q, qd, JointVector::Zero(), q, qd, JointVector::Zero()});
  }
  if (config.enforce_joint_limits && out.max_joint_limit_excursion_rad > 0) {
    stop(sim::DivergenceReason::JointLimit, 0.0);
  }
  for (std::size_t step = 0; step < simulator.servo_steps() && !out.diverged; ++step) {
    const double t = static_cast<double>(step) * period;
    const sim::ControlOutput control =
        controller.control(q, qd, simulator.desired_at_step(step), gains, controller_ws);
    if (control.singular) {
      stop(sim::DivergenceReason::SingularJacobian, t);
      break;
    }
    if (!(control.error.head<3>().norm() <= config.divergence_bound_m)) {
      stop(sim::DivergenceReason::ErrorBound, t);
      break;
    }
    integrate(simulator, q, qd, control.tau, shared ? &controller_ws.dynamics.frames : nullptr,
              plant_ws);
    out.steps = step + 1;
    const double t_next = static_cast<double>(step + 1) * period;
    if (!q.allFinite() || !qd.allFinite()) {
      stop(sim::DivergenceReason::NonFiniteState, t_next);
      break;
    }
    const double excursion = joint_limit_excursion(plant, q);
    out.max_joint_limit_excursion_rad = std::max(out.max_joint_limit_excursion_rad, excursion);
    if (config.enforce_joint_limits && excursion > 0) {
      stop(sim::DivergenceReason::JointLimit, t_next);
      break;
    }
    if ((step + 1) % steps_per_sample != 0) continue;
    const sim::DesiredMotion desired = simulator.desired_at_step(step + 1);
    sim::DynamicsWorkspace& dyn = controller_ws.dynamics;
    sim::compute_joint_trig(plant, q, dyn.trig);
    sim::forward_kinematics(plant, dyn.trig, dyn.frames);
    const sim::Vector3 position_error = desired.position_m - dyn.frames.ee_position;
    const double position_norm = position_error.norm();
    double measure = position_norm;
    if (config.error_measure == sim::ErrorMeasure::Pose) {
      const sim::Vector3 rotation_error =
          sim::orientation_error(dyn.frames.ee_rotation, desired.orientation);
      measure = std::sqrt(position_error.squaredNorm() + rotation_error.squaredNorm());
    }
    error_sum += measure;
    square_sum += position_norm * position_norm;
    out.max_error_m = std::max(out.max_error_m, position_norm);
    ++out.samples;
    if (trace != nullptr) {
      trace->record({t_next, desired.position_m, dyn.frames.ee_position, q, qd, control.tau, q, qd,
                     control.tau});
    }
  }
  if (out.samples > 0) out.rms_error_m = std::sqrt(square_sum / out.samples);
  if (out.diverged) {
    out.ev = config.penalty;
  } else {
    out.ev = std::sqrt(error_sum);
    out.stop_time_s = static_cast<double>(simulator.servo_steps()) * period;
  }
  return out;
}

}  // namespace vssga::test
