// The templated kernels: Simulator::run (their double instantiation) equals the loop put
// together from the Eigen-based functions (reference_loop.hpp) bit for bit, and
// every lane kernel this machine can run equals the scalar run bit for bit, lane by lane, on
// gain sets over the search space and far beyond it (sets that diverge at different steps
// inside one chunk).
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "reference_loop.hpp"
#include "test_support.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/simulator.hpp"

namespace {

using namespace vssga;

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// Every field, bit for bit; a message naming the first field that differs.
std::string difference(const sim::SimulationOutcome& a, const sim::SimulationOutcome& b) {
  if (!same_bits(a.ev, b.ev)) return "ev";
  if (!same_bits(a.max_error_m, b.max_error_m)) return "max_error_m";
  if (!same_bits(a.rms_error_m, b.rms_error_m)) return "rms_error_m";
  if (a.diverged != b.diverged) return "diverged";
  if (a.reason != b.reason) return "reason";
  if (!same_bits(a.stop_time_s, b.stop_time_s)) return "stop_time_s";
  if (a.steps != b.steps) return "steps";
  if (a.samples != b.samples) return "samples";
  if (!same_bits(a.max_joint_limit_excursion_rad, b.max_joint_limit_excursion_rad)) {
    return "max_joint_limit_excursion_rad";
  }
  return "";
}

/// Gain sets: one in four inside the method's search space (kv 50..220, kp 1000..35000),
/// the others far beyond it (kv 0..2000, kp 0..500000), where many runs diverge, each at its
/// own step.
std::vector<sim::Gains> random_gains(std::size_t count, std::uint64_t seed) {
  test::TestRng rng(seed);
  std::vector<sim::Gains> sets(count);
  for (std::size_t i = 0; i < count; ++i) {
    const bool inside = i % 4 == 0;
    for (int k = 0; k < 6; ++k) {
      sets[i].kv[k] = inside ? rng.uniform(50, 220) : rng.uniform(0, 2000);
      sets[i].kp[k] = inside ? rng.uniform(1000, 35000) : rng.uniform(0, 500000);
    }
  }
  return sets;
}

/// A controller's model whose kinematics are not the plant's (link 3 offset by 1 mm): the
/// closed loop then computes the plant's frames itself instead of reusing the controller's.
sim::RobotModel kinematically_different_model() {
  const sim::RobotModel puma = sim::puma560();
  std::array<sim::LinkParameters, sim::kJointCount> links = puma.links();
  links[2].d_m += 1e-3;
  return sim::RobotModel(puma.name() + " (d3 + 1 mm)", links, puma.gravity_mps2(), puma.tool());
}

/// The PUMA with products of inertia on links 2 and 3 (its own are all zero): links_in_base
/// then takes the general R I R^T instead of the diagonal inertias' column scaling.
sim::RobotModel model_with_products_of_inertia() {
  const sim::RobotModel puma = sim::puma560();
  std::array<sim::LinkParameters, sim::kJointCount> links = puma.links();
  links[1].inertia_kgm2(0, 1) = links[1].inertia_kgm2(1, 0) = 0.01;
  links[2].inertia_kgm2(1, 2) = links[2].inertia_kgm2(2, 1) = -0.004;
  return sim::RobotModel(puma.name() + " (products of inertia)", links, puma.gravity_mps2(),
                         puma.tool());
}

/// A 1 s run of case 1 (1000 servo steps), to keep 1000 sets per kernel affordable.
sim::Simulator short_simulator(
    sim::SimulationConfig config = {},
    const sim::RobotModel& controller = sim::puma560().with_model_error(1.1, 0.9, 0.5),
    const sim::RobotModel& plant = sim::puma560()) {
  sim::TrajectoryConfig trajectory = sim::case_trajectory(1);
  trajectory.total_time_s = 1.0;
  trajectory.ramp_time_s = 0.25;
  trajectory.end_m.x() = 0.38;
  return sim::Simulator(plant, controller, trajectory, config);
}

}  // namespace

TEST_CASE("lanes: the templated scalar loop equals the Eigen-based reference loop bit for bit") {
  struct Variant {
    const char* name;
    sim::SimulationConfig config;
    bool other_kinematics = false;     ///< the controller's a, d, alpha differ from the plant's
    bool products_of_inertia = false;  ///< plant and controller with off-diagonal inertias
  };
  std::vector<Variant> variants(7);
  variants[0].name = "defaults (RK4, full friction)";
  variants[1].name = "semi-implicit Euler, 2 substeps, viscous friction";
  variants[1].config.integrator = sim::Integrator::SemiImplicitEuler;
  variants[1].config.substeps = 2;
  variants[1].config.plant_friction = sim::FrictionMode::Viscous;
  variants[2].name = "pose error measure, no friction";
  variants[2].config.error_measure = sim::ErrorMeasure::Pose;
  variants[2].config.plant_friction = sim::FrictionMode::None;
  variants[3].name = "joint limits enforced";
  variants[3].config.enforce_joint_limits = true;
  variants[4].name = "tight condition bound (singular stops)";
  variants[4].config.max_condition_number = 30;
  variants[5].name = "the controller's kinematics not the plant's (no shared frames)";
  variants[5].other_kinematics = true;
  variants[6].name = "products of inertia in the plant and the controller";
  variants[6].products_of_inertia = true;
  const std::vector<sim::Gains> sets = random_gains(24, 7);
  for (const Variant& v : variants) {
    CAPTURE(v.name);
    const sim::RobotModel controller =
        v.other_kinematics      ? kinematically_different_model()
        : v.products_of_inertia ? model_with_products_of_inertia().with_model_error(1.1, 0.9, 0.5)
                                : sim::puma560().with_model_error(1.1, 0.9, 0.5);
    const sim::Simulator simulator =
        v.products_of_inertia
            ? short_simulator(v.config, controller, model_with_products_of_inertia())
            : short_simulator(v.config, controller);
    sim::SimulationWorkspace ws;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      CAPTURE(i);
      const sim::SimulationOutcome reference = test::reference_run(simulator, controller, sets[i]);
      CHECK(difference(simulator.run(sets[i], ws), reference) == "");
      sim::SimulationOutcome kernel;
      simulator.run_batch(std::span(&sets[i], 1), std::span(&kernel, 1), sim::LaneKernel{});
      CHECK(difference(kernel, reference) == "");
    }
  }
}

namespace {

struct RecordedTrace final : sim::TraceSink {
  std::vector<sim::TraceSample> samples;
  void record(const sim::TraceSample& sample) override { samples.push_back(sample); }
};

bool same_vector_bits(const auto& a, const auto& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!same_bits(a[i], b[i])) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("lanes: the trace of a run is the reference loop's, sample for sample") {
  const sim::RobotModel controller = sim::puma560().with_model_error(1.1, 0.9, 0.5);
  const sim::Simulator simulator = short_simulator({}, controller);
  sim::Gains gains;
  gains.kp.setConstant(20000);
  RecordedTrace kernel, reference;
  sim::SimulationWorkspace ws;
  (void)simulator.run(gains, ws, &kernel);
  (void)test::reference_run(simulator, controller, gains, &reference);
  REQUIRE(kernel.samples.size() == reference.samples.size());
  CHECK(kernel.samples.size() == 101);  // t = 0 and 100 samples of 10 ms
  for (std::size_t k = 0; k < kernel.samples.size(); ++k) {
    CAPTURE(k);
    const sim::TraceSample &a = kernel.samples[k], &b = reference.samples[k];
    CHECK(same_bits(a.t_s, b.t_s));
    CHECK(same_vector_bits(a.desired_m, b.desired_m));
    CHECK(same_vector_bits(a.actual_m, b.actual_m));
    CHECK(same_vector_bits(a.q, b.q));
    CHECK(same_vector_bits(a.qd, b.qd));
    CHECK(same_vector_bits(a.tau, b.tau));
  }
}

TEST_CASE("lanes: a run too long to tabulate its desired motion gives the same bits in lanes") {
  // 1.4 s at a 5 us servo period: 280 000 servo steps, above kMaxTabulatedSteps, so the
  // kernels compute the desired motion per step instead of reading the table.
  sim::TrajectoryConfig trajectory = sim::case_trajectory(1);
  trajectory.total_time_s = 1.4;
  trajectory.ramp_time_s = 0.25;
  trajectory.end_m.x() = 0.38;
  sim::SimulationConfig config;
  config.servo_period_s = 5e-6;
  config.integrator = sim::Integrator::SemiImplicitEuler;  // a fifth of RK4's cost
  const sim::RobotModel controller = sim::puma560().with_model_error(1.1, 0.9, 0.5);
  const sim::Simulator simulator(sim::puma560(), controller, trajectory, config);
  REQUIRE(simulator.servo_steps() >= sim::Simulator::kMaxTabulatedSteps);
  const std::vector<sim::Gains> sets(2, sim::Gains{});
  sim::SimulationWorkspace ws;
  const sim::SimulationOutcome scalar = simulator.run(sets[0], ws);
  CHECK_FALSE(scalar.diverged);
  CHECK(difference(scalar, test::reference_run(simulator, controller, sets[0])) == "");
  std::vector<sim::SimulationOutcome> lanes(sets.size());
  simulator.run_batch(sets, lanes, sim::lane_kernel_for(2));
  for (const auto& o : lanes) CHECK(difference(o, scalar) == "");
}

TEST_CASE("lanes: every lane kernel equals the scalar run bit for bit on 1000 gain sets") {
  const sim::Simulator simulator = short_simulator();
  const std::vector<sim::Gains> sets = random_gains(1000, 2024);
  std::vector<sim::SimulationOutcome> scalar(sets.size());
  sim::SimulationWorkspace ws;
  for (std::size_t i = 0; i < sets.size(); ++i) scalar[i] = simulator.run(sets[i], ws);
  std::size_t diverged = 0;
  std::vector<std::size_t> stop_steps;
  for (const auto& o : scalar) {
    if (o.diverged) {
      ++diverged;
      stop_steps.push_back(o.steps);
    }
  }
  // The set really exercises divergence at different steps within chunks.
  CHECK(diverged > 100);
  CHECK(diverged < sets.size() - 100);
  std::sort(stop_steps.begin(), stop_steps.end());
  CHECK(std::unique(stop_steps.begin(), stop_steps.end()) - stop_steps.begin() > 20);

  for (const sim::LaneKernel kernel : sim::available_lane_kernels()) {
    CAPTURE(sim::to_string(kernel.target));
    CAPTURE(kernel.width);
    std::vector<sim::SimulationOutcome> lanes(sets.size());
    // 1000 is not a multiple of 8 after dropping 3: the last chunk is padded.
    const std::span<const sim::Gains> first(sets.data(), sets.size() - 3);
    simulator.run_batch(first, std::span(lanes.data(), first.size()), kernel);
    simulator.run_batch(std::span(sets).subspan(first.size()),
                        std::span(lanes).subspan(first.size()), kernel);
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const std::string d = difference(lanes[i], scalar[i]);
      if (!d.empty() && ++mismatches <= 5) {
        INFO("set " << i << " differs in " << d << ": ev " << lanes[i].ev << " vs " << scalar[i].ev
                    << ", steps " << lanes[i].steps << " vs " << scalar[i].steps);
        CHECK(d == "");
      }
    }
    CHECK(mismatches == 0);
    // Reused after 1000 other sets: the first chunk again, the same bits.
    std::vector<sim::SimulationOutcome> again(static_cast<std::size_t>(kernel.width) + 1);
    simulator.run_batch(std::span(sets).first(again.size()), again, kernel);
    for (std::size_t i = 0; i < again.size(); ++i) CHECK(difference(again[i], scalar[i]) == "");
  }
}

TEST_CASE("lanes: the default run's gains give the same bits in every lane of every kernel") {
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), sim::case_trajectory(3), {});
  sim::SimulationWorkspace ws;
  const sim::Gains gains;
  const sim::SimulationOutcome reference = simulator.run(gains, ws);
  for (const sim::LaneKernel kernel : sim::available_lane_kernels()) {
    CAPTURE(sim::to_string(kernel.target));
    CAPTURE(kernel.width);
    const std::vector<sim::Gains> sets(static_cast<std::size_t>(kernel.width), gains);
    std::vector<sim::SimulationOutcome> out(sets.size());
    simulator.run_batch(sets, out, kernel);
    for (const auto& o : out) CHECK(difference(o, reference) == "");
  }
}

TEST_CASE("lanes: lane_kernel_for maps the lanes setting and refuses other values") {
  CHECK(sim::lane_kernel_for(1) == sim::LaneKernel{});
  const sim::LaneKernel automatic = sim::lane_kernel_for(0);
  const std::vector<sim::LaneKernel> available = sim::available_lane_kernels();
  CHECK(std::find(available.begin(), available.end(), automatic) != available.end());
  CHECK(automatic.width > 1);  // every x86-64 has SSE2
  for (const int lanes : {2, 4, 8}) CHECK(sim::lane_kernel_for(lanes).width == lanes);
  CHECK_THROWS_WITH_AS((void)sim::lane_kernel_for(3),
                       "lanes: expected 0 (automatic), 1 (scalar), 2, 4 or 8, found 3",
                       core::InputError);
  // The caller's name for the setting.
  CHECK_THROWS_WITH_AS((void)sim::lane_kernel_for(-2, "--lanes"),
                       "--lanes: expected 0 (automatic), 1 (scalar), 2, 4 or 8, found -2",
                       core::InputError);
}
