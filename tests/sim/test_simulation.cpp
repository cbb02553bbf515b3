// Closed-loop behaviour checked by properties (docs/METHOD.md sections 4-5).
#include <doctest/doctest.h>

#include <vector>

#include "allocation_counter.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/simulator.hpp"

namespace {

using namespace vssga;

sim::SimulationOutcome simulate(int case_number, sim::SimulationConfig config,
                                sim::Gains gains = {}, sim::TraceSink* trace = nullptr) {
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), sim::case_trajectory(case_number),
                                 config);
  sim::SimulationWorkspace ws;
  return simulator.run(gains, ws, trace);
}

sim::SimulationConfig friction(sim::FrictionMode mode) {
  sim::SimulationConfig config;
  config.plant_friction = mode;
  return config;
}

struct JointRange : sim::TraceSink {
  sim::JointVector lo = sim::JointVector::Constant(1e9), hi = sim::JointVector::Constant(-1e9);
  void record(const sim::TraceSample& s) override {
    lo = lo.cwiseMin(s.q);
    hi = hi.cwiseMax(s.q);
  }
};

}  // namespace

TEST_CASE("simulation: exact model, no friction: error below 1e-5 m on all four cases") {
  for (int c = 1; c <= 4; ++c) {
    const sim::SimulationOutcome out = simulate(c, friction(sim::FrictionMode::None));
    INFO("case " << c << " max error " << out.max_error_m);
    CHECK_FALSE(out.diverged);
    CHECK(out.samples == 500);
    CHECK(out.steps == 5000);
    CHECK(out.max_error_m < 1e-5);
  }
}

TEST_CASE("simulation: friction raises the error at least 100-fold on all four cases") {
  for (int c = 1; c <= 4; ++c) {
    const double without = simulate(c, friction(sim::FrictionMode::None)).max_error_m;
    const double with = simulate(c, friction(sim::FrictionMode::Full)).max_error_m;
    INFO("case " << c << ": " << without << " m without, " << with << " m with friction");
    CHECK(with >= 100 * without);
  }
}

TEST_CASE("simulation: viscous-only friction lies between none and full") {
  const double none = simulate(1, friction(sim::FrictionMode::None)).max_error_m;
  const double viscous = simulate(1, friction(sim::FrictionMode::Viscous)).max_error_m;
  const double full = simulate(1, friction(sim::FrictionMode::Full)).max_error_m;
  CHECK(none < viscous);
  CHECK(viscous < full);
}

TEST_CASE("simulation: RK4 at 1 ms and 0.5 ms servo periods give Ev within 1%") {
  sim::SimulationConfig fine;
  fine.servo_period_s = 0.5e-3;
  for (int c = 1; c <= 4; ++c) {
    const double coarse_ev = simulate(c, {}).ev;
    const double fine_ev = simulate(c, fine).ev;
    INFO("case " << c << ": " << coarse_ev << " vs " << fine_ev);
    CHECK(std::abs(coarse_ev - fine_ev) <= 0.01 * fine_ev);
  }
}

TEST_CASE("simulation: semi-implicit Euler converges to RK4 about linearly in the step") {
  // Same servo period (same control), integration step h = 1 ms / substeps; the distance is
  // the largest gap between the two end-effector paths over all samples. A smooth plant
  // (viscous friction only): the Coulomb switch would add a step-size-independent part.
  const auto positions = [](sim::Integrator integrator, int substeps) {
    struct Recorder : sim::TraceSink {
      std::vector<sim::Vector3> p;
      void record(const sim::TraceSample& s) override { p.push_back(s.actual_m); }
    } recorder;
    sim::SimulationConfig config = friction(sim::FrictionMode::Viscous);
    config.integrator = integrator;
    config.substeps = substeps;
    (void)simulate(1, config, {}, &recorder);
    return recorder.p;
  };
  const std::vector<sim::Vector3> reference = positions(sim::Integrator::Rk4, 4);
  std::vector<double> gaps;
  for (const int substeps : {2, 4, 8}) {
    const std::vector<sim::Vector3> euler = positions(sim::Integrator::SemiImplicitEuler, substeps);
    REQUIRE(euler.size() == reference.size());
    double gap = 0;
    for (std::size_t k = 0; k < euler.size(); ++k)
      gap = std::max(gap, (euler[k] - reference[k]).norm());
    gaps.push_back(gap);
  }
  INFO("gaps " << gaps[0] << " " << gaps[1] << " " << gaps[2]);
  CHECK(gaps[0] / gaps[1] == doctest::Approx(2.0).epsilon(0.25));
  CHECK(gaps[1] / gaps[2] == doctest::Approx(2.0).epsilon(0.25));
}

TEST_CASE("simulation: cases 1 and 2 move joints 1, 4, 6 little and joints 2, 3, 5 a lot") {
  for (const int c : {1, 2}) {
    JointRange range;
    (void)simulate(c, friction(sim::FrictionMode::None), {}, &range);
    const sim::JointVector motion = range.hi - range.lo;
    INFO("case " << c << " joint motion " << motion.transpose());
    for (const int j : {0, 3, 5}) CHECK(motion[j] < 0.01);
    for (const int j : {1, 2, 4}) CHECK(motion[j] > 0.1);
  }
}

TEST_CASE("simulation: Kp 35000, Kv 220 at a 10 ms servo period diverges with the penalty") {
  sim::SimulationConfig config;
  config.servo_period_s = 0.01;
  sim::Gains gains;
  gains.kp.setConstant(35000);
  gains.kv.setConstant(220);
  const sim::SimulationOutcome out = simulate(1, config, gains);
  CHECK(out.diverged);
  CHECK(out.ev == 1e3);
  CHECK(std::isfinite(out.max_error_m));
  CHECK(out.stop_time_s < 5.0);
}

TEST_CASE(
    "simulation: the start pose lies outside the joint-3 limit, so enforcing limits diverges at "
    "once") {
  const sim::SimulationOutcome free_run = simulate(1, {});
  CHECK(free_run.max_joint_limit_excursion_rad ==
        doctest::Approx(4.5 * 3.141592653589793 / 180).epsilon(0.05));
  sim::SimulationConfig enforced;
  enforced.enforce_joint_limits = true;
  const sim::SimulationOutcome out = simulate(1, enforced);
  CHECK(out.diverged);
  CHECK(out.reason == sim::DivergenceReason::JointLimit);
  CHECK(out.ev == 1e3);
}

TEST_CASE("simulation: the same gains give bit-identical outcomes, fresh or reused workspace") {
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), sim::case_trajectory(3), {});
  sim::SimulationWorkspace a, b;
  sim::Gains other;
  other.kp.setConstant(20000);
  (void)simulator.run(other, b);
  const sim::SimulationOutcome first = simulator.run({}, a);
  const sim::SimulationOutcome second = simulator.run({}, b);
  CHECK(first.ev == second.ev);
  CHECK(first.max_error_m == second.max_error_m);
}

TEST_CASE("simulation: a whole run allocates nothing") {
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), sim::case_trajectory(4), {});
  sim::SimulationWorkspace ws;
  const std::size_t before = test::allocation_count();
  const sim::SimulationOutcome out = simulator.run({}, ws);
  CHECK(test::allocation_count() == before);
  CHECK(out.steps == 5000);
}

TEST_CASE("simulation: a path out of reach is refused before simulating, with time and pose") {
  sim::TrajectoryConfig far = sim::case_trajectory(1);
  far.end_m = {1.5, -0.15, 0.0};
  CHECK_THROWS_WITH_AS(
      sim::Simulator(sim::puma560(), sim::puma560(), far, {}),
      doctest::Contains("trajectory: expected a path inside the workspace, found t = "),
      core::InputError);
}

TEST_CASE("simulation: bad settings are named") {
  sim::SimulationConfig config;
  config.servo_period_s = 0.003;
  CHECK_THROWS_WITH_AS(config.validate(sim::case_trajectory(1)),
                       "simulation.servo_period_s: expected a period that divides the sample "
                       "period 0.01 s, found 0.003",
                       core::InputError);
  config.servo_period_s = -1;
  CHECK_THROWS_WITH_AS(config.validate(sim::case_trajectory(1)),
                       "simulation.servo_period_s: expected a finite period > 0 s, found -1",
                       core::InputError);
}
