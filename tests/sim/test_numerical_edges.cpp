// Numerical edge cases: every one gives finite numbers or a clean "diverged" with the penalty,
// never NaN, never an exception from inside a run.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include "test_support.hpp"
#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/simulator.hpp"

namespace {

using namespace vssga;

/// A short motion (0.5 s) so that many runs stay cheap.
sim::TrajectoryConfig short_case(int number) {
  sim::TrajectoryConfig t = sim::case_trajectory(number);
  t.total_time_s = 0.5;
  t.ramp_time_s = 0.125;
  return t;
}

/// Either a finite Ev with errors inside the bound, or diverged with the penalty and a reason.
void check_clean(const sim::SimulationOutcome& out, const sim::SimulationConfig& config) {
  CHECK(std::isfinite(out.ev));
  CHECK(std::isfinite(out.max_error_m));
  CHECK(std::isfinite(out.rms_error_m));
  CHECK(std::isfinite(out.max_joint_limit_excursion_rad));
  if (out.diverged) {
    CHECK(out.ev == config.penalty);
    CHECK(out.reason != sim::DivergenceReason::None);
  } else {
    CHECK(out.ev >= 0);
    CHECK(out.max_error_m <= config.divergence_bound_m);
    CHECK(out.reason == sim::DivergenceReason::None);
  }
}

sim::Gains gains_of(const sim::Vector6& kv, const sim::Vector6& kp) {
  sim::Gains g;
  g.kv = kv;
  g.kp = kp;
  return g;
}

}  // namespace

TEST_CASE("edges: gains at the corners of the search space give finite Ev or a clean divergence") {
  // The method's space: Kv in [50, 220], Kp in [1000, 35000] on every axis.
  test::TestRng rng(4096);
  for (const int number : {1, 3}) {
    for (const sim::Integrator integrator :
         {sim::Integrator::Rk4, sim::Integrator::SemiImplicitEuler}) {
      sim::SimulationConfig config;
      config.integrator = integrator;
      const sim::Simulator simulator(sim::puma560(), sim::puma560(), short_case(number), config);
      sim::SimulationWorkspace ws;
      int runs = 0, diverged = 0;
      // The four uniform corners, then 28 random ones of the 4096.
      for (int corner = 0; corner < 32; ++corner) {
        sim::Vector6 kv, kp;
        for (int i = 0; i < 6; ++i) {
          const bool kv_high = corner < 4 ? (corner & 1) != 0 : (rng.next() & 1) != 0;
          const bool kp_high = corner < 4 ? (corner & 2) != 0 : (rng.next() & 1) != 0;
          kv[i] = kv_high ? 220.0 : 50.0;
          kp[i] = kp_high ? 35000.0 : 1000.0;
        }
        const sim::SimulationOutcome out = simulator.run(gains_of(kv, kp), ws);
        INFO("case " << number << ", corner " << corner << ", kv " << kv.transpose() << ", kp "
                     << kp.transpose());
        check_clean(out, config);
        ++runs;
        diverged += out.diverged ? 1 : 0;
      }
      CHECK(runs == 32);
      MESSAGE("case " << number
                      << std::string(integrator == sim::Integrator::Rk4 ? " rk4" : " euler") << ": "
                      << diverged << " of 32 corners diverged");
    }
  }
}

TEST_CASE("edges: gains far outside the space (1e-300 .. 1e300) diverge cleanly, never NaN") {
  const sim::SimulationConfig config;
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), short_case(1), config);
  sim::SimulationWorkspace ws;
  for (const double kv : {1e-300, 1e-9, 1e6, 1e150, 1e300}) {
    for (const double kp : {1e-300, 1e-9, 1e9, 1e150, 1e300}) {
      INFO("kv " << kv << ", kp " << kp);
      check_clean(
          simulator.run(gains_of(sim::Vector6::Constant(kv), sim::Vector6::Constant(kp)), ws),
          config);
    }
  }
}

TEST_CASE("edges: exactly zero joint velocity gets no Coulomb torque, and finite dynamics") {
  const sim::RobotModel model = sim::puma560();
  const sim::JointVector q = *sim::puma560_named_pose("qn");
  sim::DynamicsWorkspace ws;
  for (const double zero : {0.0, -0.0}) {
    const sim::JointVector qd = sim::JointVector::Constant(zero);
    CHECK(sim::friction_torque(model, qd, sim::FrictionMode::Full) == sim::JointVector::Zero());
    const sim::JointVector tau =
        sim::inverse_dynamics(model, q, qd, sim::JointVector::Zero(), {}, ws);
    CHECK(tau.allFinite());
    CHECK(sim::forward_dynamics(model, q, qd, tau, {}, ws).allFinite());
  }
  // The smallest velocities either side of zero already get the full Coulomb torque.
  const double tiny = std::numeric_limits<double>::denorm_min();
  const sim::JointVector up =
      sim::friction_torque(model, sim::JointVector::Constant(tiny), sim::FrictionMode::Full);
  const sim::JointVector down =
      sim::friction_torque(model, sim::JointVector::Constant(-tiny), sim::FrictionMode::Full);
  for (int j = 0; j < 6; ++j) {
    CHECK(up[j] ==
          doctest::Approx(model.actuator(static_cast<std::size_t>(j)).coulomb_positive_nm));
    CHECK(down[j] ==
          doctest::Approx(model.actuator(static_cast<std::size_t>(j)).coulomb_negative_nm));
  }
}

TEST_CASE("edges: a motion that starts and stays at rest on the path: zero error stays finite") {
  // Start and end equal, no wave: the desired pose never moves, the arm starts on it at rest,
  // so the error is zero to rounding from the first sample (Ev = sqrt of a sum of ~0).
  sim::TrajectoryConfig still = short_case(1);
  still.end_m = still.start_m;
  still.amplitude_m = 0;
  for (const sim::FrictionMode friction : {sim::FrictionMode::None, sim::FrictionMode::Full}) {
    for (const sim::ErrorMeasure measure : {sim::ErrorMeasure::Position, sim::ErrorMeasure::Pose}) {
      sim::SimulationConfig config;
      config.plant_friction = friction;
      config.error_measure = measure;
      const sim::Simulator simulator(sim::puma560(), sim::puma560(), still, config);
      sim::SimulationWorkspace ws;
      const sim::SimulationOutcome out = simulator.run({}, ws);
      check_clean(out, config);
      CHECK_FALSE(out.diverged);
      // Exact model, no friction: nothing moves it. With friction (which the controller does
      // not model) the first torque ripple leaves a few tens of micrometres.
      CHECK(out.max_error_m < (friction == sim::FrictionMode::None ? 1e-6 : 1e-3));
    }
  }
}

TEST_CASE("edges: states at and beyond the joint limits") {
  const sim::RobotModel model = sim::puma560();
  sim::DynamicsWorkspace ws;
  // Exactly at each limit, and far beyond (angles are periodic; 1e6 rad is still a number).
  for (const int side : {0, 1}) {
    sim::JointVector q;
    for (int j = 0; j < 6; ++j) {
      const auto& link = model.link(static_cast<std::size_t>(j));
      q[j] = side == 0 ? link.q_min_rad : link.q_max_rad;
    }
    const sim::JointVector qd = sim::JointVector::Constant(2.0);
    CHECK(sim::inverse_dynamics(model, q, qd, qd, {}, ws).allFinite());
    CHECK(sim::forward_dynamics(model, q, qd, sim::JointVector::Zero(), {}, ws).allFinite());
  }
  const sim::JointVector far = sim::JointVector::Constant(1e6);
  CHECK(sim::inverse_dynamics(model, far, far * 0, far * 0, {}, ws).allFinite());

  // Limits hugging the start configuration: enforcing them ends the run as diverged, cleanly.
  sim::SimulationConfig config;
  config.enforce_joint_limits = true;
  const sim::Simulator free_sim(model, model, short_case(1), sim::SimulationConfig{});
  std::array<sim::LinkParameters, 6> links = model.links();
  for (int j = 0; j < 6; ++j) {
    const double q0 = free_sim.initial_q()[j];
    links[static_cast<std::size_t>(j)].q_min_rad = q0 - 1e-9;
    links[static_cast<std::size_t>(j)].q_max_rad = q0 + 1e-9;
  }
  const sim::RobotModel tight("tight limits", links, model.gravity_mps2(), model.tool());
  const sim::Simulator simulator(tight, tight, short_case(1), config);
  sim::SimulationWorkspace sws;
  const sim::SimulationOutcome out = simulator.run({}, sws);
  check_clean(out, config);
  CHECK(out.diverged);
  CHECK(out.reason == sim::DivergenceReason::JointLimit);
  CHECK(out.stop_time_s > 0);  // inside the limits at t = 0, out after the first steps
}
