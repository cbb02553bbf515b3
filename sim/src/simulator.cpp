#include "vssga/sim/simulator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "vssga/core/error.hpp"

namespace vssga::sim {
namespace {

using core::InputError;

bool all_finite(const JointVector& v) noexcept {
  return v.allFinite();
}

Matrix4 pose_of(const DesiredMotion& m) {
  Matrix4 pose = Matrix4::Identity();
  pose.topLeftCorner<3, 3>() = m.orientation;
  pose.block<3, 1>(0, 3) = m.position_m;
  return pose;
}

}  // namespace

const char* to_string(DivergenceReason reason) noexcept {
  switch (reason) {
    case DivergenceReason::None:
      return "none";
    case DivergenceReason::NonFiniteState:
      return "non-finite state";
    case DivergenceReason::ErrorBound:
      return "position error above the bound";
    case DivergenceReason::SingularJacobian:
      return "near-singular Jacobian";
    case DivergenceReason::JointLimit:
      return "joint limit";
  }
  return "unknown";
}

void SimulationConfig::validate(const TrajectoryConfig& trajectory) const {
  trajectory.validate();
  if (!(servo_period_s > 0) || !std::isfinite(servo_period_s)) {
    throw InputError("simulation.servo_period_s", "a finite period > 0 s",
                     core::format_number(servo_period_s));
  }
  const double ratio = trajectory.sample_period_s / servo_period_s;
  if (!(ratio >= 1) || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw InputError(
        "simulation.servo_period_s",
        fmt::format("a period that divides the sample period {} s", trajectory.sample_period_s),
        core::format_number(servo_period_s));
  }
  if (substeps < 1 || substeps > kMaxSubsteps) {
    throw InputError("simulation.substeps", fmt::format("an integer in 1..{}", kMaxSubsteps),
                     std::to_string(substeps));
  }
  // A bound on the work of one run, so a typo (1e-9 for 1e-3) is refused instead of running
  // for days: 10^7 integrator steps is 2000 times the method's run and about a minute of CPU.
  const double integrator_steps = trajectory.total_time_s / servo_period_s * substeps;
  if (!(integrator_steps <= kMaxIntegratorSteps)) {
    throw InputError(
        "simulation.servo_period_s",
        fmt::format("at most {} integrator steps per run (total_time_s / "
                    "servo_period_s * substeps)",
                    kMaxIntegratorSteps),
        fmt::format("{} ({:.3g} steps)", core::format_number(servo_period_s), integrator_steps));
  }
  if (!(divergence_bound_m > 0) || !std::isfinite(divergence_bound_m)) {
    throw InputError("simulation.divergence_bound_m", "a finite bound > 0 m",
                     core::format_number(divergence_bound_m));
  }
  if (!(max_condition_number > 1) || !std::isfinite(max_condition_number)) {
    throw InputError("simulation.max_condition_number", "a finite bound > 1",
                     core::format_number(max_condition_number));
  }
  if (!(penalty > 0) || !std::isfinite(penalty)) {
    throw InputError("simulation.penalty", "a finite penalty > 0", core::format_number(penalty));
  }
}

Simulator::Simulator(RobotModel plant, RobotModel controller_model, TrajectoryConfig trajectory,
                     SimulationConfig config)
    : plant_(std::move(plant)),
      controller_((config.validate(trajectory), std::move(controller_model)),
                  config.max_condition_number),
      trajectory_(trajectory),
      config_(config),
      plant_options_{true, true, config.plant_friction} {
  const std::size_t samples = static_cast<std::size_t>(trajectory.sample_count());
  steps_per_sample_ =
      static_cast<std::size_t>(std::lround(trajectory.sample_period_s / config.servo_period_s));
  servo_steps_ = samples * steps_per_sample_;
  try {
    initial_q_ =
        inverse_kinematics(plant_, pose_of(trajectory_.at(0.0)), config.initial_configuration);
  } catch (const InputError& e) {
    if (e.field() != "pose") throw;  // e.g. "robot": an arm the solver does not handle
    const Vector3 p = trajectory_.at(0.0).position_m;
    throw InputError("trajectory", "a start pose the arm can reach",
                     fmt::format("t = 0 s, position ({:.4f}, {:.4f}, {:.4f}) m unreachable ({})",
                                 p.x(), p.y(), p.z(), e.what()));
  }
  check_path();
}

void Simulator::check_path() const {
  // Solve IK along the whole path at every sample: a pose out of reach, a Jacobian near a
  // singularity, or a jump in the solution (a configuration change) refuses the trajectory.
  const TrajectoryConfig& tc = trajectory_.config();
  const int samples = tc.sample_count();
  JointVector previous = initial_q_;
  ControllerWorkspace ws;
  for (int k = 0; k <= samples; ++k) {
    const double t = k * tc.sample_period_s;
    const DesiredMotion desired = trajectory_.at(t);
    const auto where = [&] {
      return fmt::format("t = {:.3f} s, position ({:.4f}, {:.4f}, {:.4f}) m", t,
                         desired.position_m.x(), desired.position_m.y(), desired.position_m.z());
    };
    JointVector q;
    try {
      q = inverse_kinematics(plant_, pose_of(desired), config_.initial_configuration);
    } catch (const InputError& e) {
      throw InputError("trajectory", "a path inside the workspace",
                       fmt::format("{} unreachable ({})", where(), e.what()));
    }
    compute_joint_trig(plant_, q, ws.dynamics.trig);
    forward_kinematics(plant_, ws.dynamics.trig, ws.dynamics.frames);
    geometric_jacobian(ws.dynamics.frames, ws.jacobian);
    ws.lu.compute(ws.jacobian);
    if (!(ws.lu.rcond() * config_.max_condition_number >= 1.0)) {
      throw InputError("trajectory", "a path clear of singularities",
                       fmt::format("{}: Jacobian condition number about {:.3g} (bound {:.3g})",
                                   where(), 1.0 / ws.lu.rcond(), config_.max_condition_number));
    }
    double jump = 0;
    for (int j = 0; j < 6; ++j) {
      jump = std::max(jump, std::abs(std::remainder(q[j] - previous[j], 2 * std::numbers::pi)));
    }
    if (jump > 0.5) {
      throw InputError("trajectory", "a path that keeps one arm configuration",
                       fmt::format("{}: the solution jumps by {:.3f} rad (a singularity is "
                                   "crossed)",
                                   where(), jump));
    }
    previous = q;
  }
}

double Simulator::joint_limit_excursion(const JointVector& q) const noexcept {
  // Angles are compared modulo 2 pi: the distance from the nearest equivalent angle.
  constexpr double kTwoPi = 2 * std::numbers::pi;
  double worst = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const LinkParameters& link = plant_.link(j);
    const double value = q[static_cast<Eigen::Index>(j)];
    double best = INFINITY;
    for (int turns = -2; turns <= 2; ++turns) {
      const double shifted = value + turns * kTwoPi;
      const double outside = std::max({link.q_min_rad - shifted, shifted - link.q_max_rad, 0.0});
      best = std::min(best, outside);
    }
    worst = std::max(worst, best);
  }
  return worst;
}

void Simulator::integrate(JointVector& q, JointVector& qd, const JointVector& tau,
                          DynamicsWorkspace& ws) const {
  const double h = config_.servo_period_s / config_.substeps;
  for (int sub = 0; sub < config_.substeps; ++sub) {
    if (config_.integrator == Integrator::SemiImplicitEuler) {
      const JointVector qdd = forward_dynamics(plant_, q, qd, tau, plant_options_, ws);
      qd += h * qdd;
      q += h * qd;
      continue;
    }
    const JointVector a1 = forward_dynamics(plant_, q, qd, tau, plant_options_, ws);
    const JointVector v2 = qd + (h / 2) * a1;
    const JointVector a2 = forward_dynamics(plant_, q + (h / 2) * qd, v2, tau, plant_options_, ws);
    const JointVector v3 = qd + (h / 2) * a2;
    const JointVector a3 = forward_dynamics(plant_, q + (h / 2) * v2, v3, tau, plant_options_, ws);
    const JointVector v4 = qd + h * a3;
    const JointVector a4 = forward_dynamics(plant_, q + h * v3, v4, tau, plant_options_, ws);
    q += (h / 6) * (qd + 2 * v2 + 2 * v3 + v4);
    qd += (h / 6) * (a1 + 2 * a2 + 2 * a3 + a4);
  }
}

SimulationOutcome Simulator::run(const Gains& gains, SimulationWorkspace& ws,
                                 TraceSink* trace) const {
  SimulationOutcome out;
  JointVector q = initial_q_;
  JointVector qd = JointVector::Zero();
  JointVector tau = JointVector::Zero();
  const double period = config_.servo_period_s;
  double error_sum = 0;   // sum of ||e(k)|| (the measure chosen for Ev)
  double square_sum = 0;  // sum of ||e_position(k)||^2

  out.max_joint_limit_excursion_rad = joint_limit_excursion(q);
  if (trace != nullptr) {
    const DesiredMotion d = trajectory_.at(0.0);
    trace->record({0.0, d.position_m, d.position_m, q, qd, tau});
  }
  const auto stop = [&](DivergenceReason reason, double t) {
    out.diverged = true;
    out.reason = reason;
    out.stop_time_s = t;
  };
  if (config_.enforce_joint_limits && out.max_joint_limit_excursion_rad > 0) {
    stop(DivergenceReason::JointLimit, 0.0);
  }

  for (std::size_t step = 0; step < servo_steps_ && !out.diverged; ++step) {
    const double t = static_cast<double>(step) * period;
    const ControlOutput control =
        controller_.control(q, qd, trajectory_.at(t), gains, ws.controller);
    if (control.singular) {
      stop(DivergenceReason::SingularJacobian, t);
      break;
    }
    if (!(control.error.head<3>().norm() <= config_.divergence_bound_m)) {
      stop(DivergenceReason::ErrorBound, t);
      break;
    }
    tau = control.tau;
    integrate(q, qd, tau, ws.plant);
    out.steps = step + 1;
    const double t_next = static_cast<double>(step + 1) * period;
    if (!all_finite(q) || !all_finite(qd)) {
      stop(DivergenceReason::NonFiniteState, t_next);
      break;
    }
    const double excursion = joint_limit_excursion(q);
    out.max_joint_limit_excursion_rad = std::max(out.max_joint_limit_excursion_rad, excursion);
    if (config_.enforce_joint_limits && excursion > 0) {
      stop(DivergenceReason::JointLimit, t_next);
      break;
    }
    if ((step + 1) % steps_per_sample_ != 0) continue;

    // An error sample at t = k * sample period.
    const DesiredMotion desired = trajectory_.at(t_next);
    DynamicsWorkspace& dyn = ws.controller.dynamics;
    compute_joint_trig(plant_, q, dyn.trig);
    forward_kinematics(plant_, dyn.trig, dyn.frames);
    const Vector3 position_error = desired.position_m - dyn.frames.ee_position;
    const double position_norm = position_error.norm();
    double measure = position_norm;
    if (config_.error_measure == ErrorMeasure::Pose) {
      const Vector3 rotation_error = orientation_error(dyn.frames.ee_rotation, desired.orientation);
      measure = std::sqrt(position_error.squaredNorm() + rotation_error.squaredNorm());
    }
    error_sum += measure;
    square_sum += position_norm * position_norm;
    out.max_error_m = std::max(out.max_error_m, position_norm);
    ++out.samples;
    if (trace != nullptr) {
      trace->record({t_next, desired.position_m, dyn.frames.ee_position, q, qd, tau});
    }
  }

  if (out.samples > 0) out.rms_error_m = std::sqrt(square_sum / out.samples);
  if (out.diverged) {
    out.ev = config_.penalty;
  } else {
    out.ev = std::sqrt(error_sum);
    out.stop_time_s = static_cast<double>(servo_steps_) * period;
  }
  return out;
}

}  // namespace vssga::sim
