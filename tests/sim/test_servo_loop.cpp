// The servo loop between plant and controller (docs/METHOD.md section 4.1): each stage on
// hand-computed sequences, then in whole runs (delay shifts, clips, common random numbers),
// lanes against the scalar loop, and the refusals of out-of-range settings.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "kernel_types.hxx"
#include "test_support.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/simulator.hpp"

#define VSSGA_KERNEL_NS servo_test_kernels
#include "kernels.hxx"
#undef VSSGA_KERNEL_NS

namespace {

using namespace vssga;
namespace kern = vssga::sim::detail::servo_test_kernels;

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// Every servo step: the plant's state and what the loop did.
struct EveryStep final : sim::TraceSink {
  std::vector<sim::TraceSample> samples;
  void record(const sim::TraceSample& sample) override { samples.push_back(sample); }
  [[nodiscard]] std::size_t record_every_steps() const override { return 1; }
};

/// A 1 s run of case 1 under `servo` (1000 servo steps).
sim::Simulator short_simulator(const sim::ServoLoopConfig& servo) {
  sim::TrajectoryConfig trajectory = sim::case_trajectory(1);
  trajectory.total_time_s = 1.0;
  trajectory.ramp_time_s = 0.25;
  trajectory.end_m.x() = 0.38;
  sim::SimulationConfig config;
  config.servo = servo;
  return sim::Simulator(sim::puma560(), sim::puma560().with_model_error(1.1, 0.9, 0.5), trajectory,
                        config);
}

sim::ServoLoopConfig noisy_puma() {
  sim::ServoLoopConfig servo = sim::puma560_servo_loop();
  servo.noise_sigma_rad.fill(2e-4);
  servo.noise_seed = 11;
  return servo;
}

}  // namespace

TEST_CASE("servo stages: an encoder count is the floor, noise comes first, 0 counts is exact") {
  sim::detail::ServoInputs servo{};
  servo.measure = true;
  for (double& c : servo.counts_per_rad) c = 1000;
  servo.counts_per_rad[5] = 0;  // joint 6 exact
  const double q[6] = {0.0012345, -0.0012345, 0.0, 0.0005, 2.0009999, 0.123456789};
  const double noise[6] = {0, 0, -1e-9, 0.0006, 0, 1e-3};
  double measured[6];
  kern::measure_angles(servo, nullptr, q, measured);
  CHECK(measured[0] == 0.001);   // floor(1.2345) = 1
  CHECK(measured[1] == -0.002);  // floor(-1.2345) = -2: one count below, not towards zero
  CHECK(measured[2] == 0.0);
  CHECK(measured[3] == 0.0);   // 0.5 counts: not yet a line
  CHECK(measured[4] == 2.0);   // 2000.9999 counts
  CHECK(measured[5] == q[5]);  // not quantised
  kern::measure_angles(servo, noise, q, measured);
  CHECK(measured[2] == -0.001);  // the noise is counted by the encoder
  CHECK(measured[3] == 0.001);   // 0.0011 rad: 1 count
  CHECK(measured[5] == q[5] + 1e-3);
}

TEST_CASE("servo stages: the difference and the filtered velocity on a hand-computed ramp") {
  sim::detail::ServoInputs servo{};
  const double angles[4][6] = {{0, 0, 0, 0, 0, 0},
                               {0.001, 0, 0, 0, 0, -0.002},
                               {0.003, 0, 0, 0, 0, -0.004},
                               {0.006, 0, 0, 0, 0, -0.004}};
  kern::VelocityEstimator<double> estimator{};
  estimator.start(angles[0]);
  double v[6];
  servo.velocity = sim::VelocityEstimate::Difference;
  const double expected_difference[4] = {0, 1, 2, 3};  // joint 1 [rad/s] at T = 1 ms
  for (int n = 0; n < 4; ++n) {
    estimator.estimate(servo, 1e-3, angles[n], v);
    CHECK(v[0] == doctest::Approx(expected_difference[n]).epsilon(1e-12));
    CHECK(v[1] == 0.0);
  }
  CHECK(v[5] == 0.0);
  servo.velocity = sim::VelocityEstimate::Filtered;
  servo.filter_gain = 0.5;
  estimator.start(angles[0]);
  // v_f(n) = v_f(n-1) + 0.5 (v(n) - v_f(n-1)) from v_f(-1) = 0: 0, 0.5, 1.25, 2.125.
  const double expected_filtered[4] = {0, 0.5, 1.25, 2.125};
  for (int n = 0; n < 4; ++n) {
    estimator.estimate(servo, 1e-3, angles[n], v);
    CHECK(v[0] == doctest::Approx(expected_filtered[n]).epsilon(1e-12));
  }
}

TEST_CASE("servo stages: the clip limits and counts, the delay holds d periods of nothing first") {
  sim::detail::ServoInputs servo{};
  for (double& limit : servo.torque_limit_nm) limit = 10;
  double tau[6] = {12, -15, 5, 10, -10, 0};
  double saturated[6] = {};
  kern::clip_torque(servo, true, tau, saturated);
  const double clipped[6] = {10, -10, 5, 10, -10, 0};
  for (int j = 0; j < 6; ++j) CHECK(tau[j] == clipped[j]);
  const double counts[6] = {1, 1, 0, 0, 0, 0};  // a torque at the limit is not clipped
  for (int j = 0; j < 6; ++j) CHECK(saturated[j] == counts[j]);
  double again[6] = {12, 0, 0, 0, 0, 0};
  kern::clip_torque(servo, false, again, saturated);  // a stopped lane: clipped, not counted
  CHECK(again[0] == 10);
  CHECK(saturated[0] == 1);

  kern::TorqueDelay<double> delay{};
  delay.start();
  for (std::size_t n = 0; n < 6; ++n) {
    const double commanded[6] = {double(n + 1), 0, 0, 0, 0, -double(n + 1)};
    double applied[6];
    delay.pass(2, n, commanded, applied);
    CHECK(applied[0] == (n < 2 ? 0.0 : double(n - 1)));
    CHECK(applied[5] == (n < 2 ? 0.0 : -double(n - 1)));
  }
}

TEST_CASE("servo loop: with a delay of d the applied torques are the commands of d steps before") {
  for (const int d : {1, 3}) {
    CAPTURE(d);
    sim::ServoLoopConfig servo;
    servo.delay_periods = d;
    const sim::Simulator simulator = short_simulator(servo);
    EveryStep trace;
    sim::SimulationWorkspace ws;
    const sim::SimulationOutcome out = simulator.run({}, ws, &trace);
    REQUIRE_FALSE(out.diverged);
    REQUIRE(trace.samples.size() == simulator.servo_steps() + 1);
    // samples[n + 1] holds the period of step n.
    for (std::size_t n = 0; n < simulator.servo_steps(); ++n) {
      const sim::TraceSample& now = trace.samples[n + 1];
      for (int j = 0; j < 6; ++j) {
        const double expected =
            n < static_cast<std::size_t>(d) ? 0.0 : trace.samples[n + 1 - d].tau_commanded[j];
        if (!same_bits(now.tau[j], expected)) {
          FAIL("step " << n << ", joint " << j + 1 << ": applied " << now.tau[j] << ", expected "
                       << expected);
        }
      }
    }
  }
}

TEST_CASE("servo loop: torque limits clip the applied torque, count the steps, report the peak") {
  sim::ServoLoopConfig servo;
  servo.torque_limit_nm = {97.6, 30.0, 89.4, 24.2, 20.1, 21.3};  // joint 2 far below its need
  const sim::Simulator simulator = short_simulator(servo);
  EveryStep trace;
  sim::SimulationWorkspace ws;
  const sim::SimulationOutcome out = simulator.run({}, ws, &trace);
  std::array<double, 6> peak{}, clipped_steps{};
  for (std::size_t k = 1; k <= out.steps; ++k) {
    const sim::TraceSample& s = trace.samples[k];
    for (int j = 0; j < 6; ++j) {
      CHECK(std::abs(s.tau[j]) <= servo.torque_limit_nm[j]);
      peak[j] = std::max(peak[j], std::abs(s.tau_commanded[j]));
      clipped_steps[j] += std::abs(s.tau_commanded[j]) > servo.torque_limit_nm[j];
    }
  }
  CHECK(clipped_steps[1] > 0);  // gravity alone needs more than 30 N m at joint 2
  for (int j = 0; j < 6; ++j) {
    CAPTURE(j);
    CHECK(same_bits(out.peak_torque_nm[j], peak[j]));
    CHECK(out.peak_torque_ratio[j] == doctest::Approx(peak[j] / servo.torque_limit_nm[j]));
    CHECK(out.saturated_fraction[j] ==
          doctest::Approx(clipped_steps[j] / static_cast<double>(out.steps)));
  }
  // Without limits: nothing clipped, and the ratio is against the PUMA 560's torques.
  const sim::SimulationOutcome ideal = short_simulator({}).run({}, ws);
  for (int j = 0; j < 6; ++j) {
    CHECK(ideal.saturated_fraction[j] == 0.0);
    CHECK(ideal.peak_torque_ratio[j] ==
          doctest::Approx(ideal.peak_torque_nm[j] / sim::kPuma560MaxTorqueNm[j]));
    CHECK(ideal.peak_torque_nm[j] > 0);
  }
}

TEST_CASE("servo loop: the noise is common to every gain set, set by its seed, of its sigma") {
  sim::ServoLoopConfig servo;
  servo.noise_sigma_rad = {1e-4, 2e-4, 3e-4, 1e-4, 1e-4, 0};
  servo.noise_seed = 5;
  const sim::Simulator simulator = short_simulator(servo);
  const sim::Simulator again = short_simulator(servo);
  servo.noise_seed = 6;
  const sim::Simulator other_seed = short_simulator(servo);
  double squares = 0;
  bool any_different = false;
  for (std::size_t n = 0; n < simulator.servo_steps(); ++n) {
    const std::array<double, 6> w = simulator.measurement_noise_rad(n);
    CHECK(w == again.measurement_noise_rad(n));
    any_different = any_different || w != other_seed.measurement_noise_rad(n);
    CHECK(w[5] == 0.0);
    squares += w[1] * w[1];
  }
  CHECK(any_different);
  const double sigma = std::sqrt(squares / static_cast<double>(simulator.servo_steps()));
  CHECK(sigma == doctest::Approx(2e-4).epsilon(0.08));  // 1000 draws: 2.2 % standard error
  // In a run the controller sees q + w(n), bit for bit, whatever the gains.
  sim::Gains stiff;
  stiff.kp.setConstant(30000);
  for (const sim::Gains& gains : {sim::Gains{}, stiff}) {
    EveryStep trace;
    sim::SimulationWorkspace ws;
    (void)simulator.run(gains, ws, &trace);
    for (std::size_t n = 0; n + 1 < trace.samples.size(); ++n) {
      const std::array<double, 6> w = simulator.measurement_noise_rad(n);
      for (int j = 0; j < 6; ++j) {
        const double seen = trace.samples[n + 1].q_measured[j];
        if (!same_bits(seen, trace.samples[n].q[j] + w[j])) {
          FAIL("step " << n << ", joint " << j + 1 << ": measured " << seen);
        }
      }
    }
  }
}

TEST_CASE("servo loop: every lane kernel equals the scalar loop under the puma loop with noise") {
  for (const bool filtered : {false, true}) {
    CAPTURE(filtered);
    sim::ServoLoopConfig servo = noisy_puma();
    if (filtered) {
      servo.velocity_estimate = sim::VelocityEstimate::Filtered;
      servo.velocity_cutoff_hz = 80;
    }
    const sim::Simulator simulator = short_simulator(servo);
    test::TestRng rng(17);
    std::vector<sim::Gains> sets(20);
    for (sim::Gains& g : sets) {
      for (int k = 0; k < 6; ++k) {
        g.kv[k] = rng.uniform(50, 600);
        g.kp[k] = rng.uniform(1000, 200000);
      }
    }
    std::vector<sim::SimulationOutcome> scalar(sets.size());
    sim::SimulationWorkspace ws;
    std::size_t diverged = 0;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      scalar[i] = simulator.run(sets[i], ws);
      diverged += scalar[i].diverged;
    }
    CHECK(diverged < sets.size());
    for (const sim::LaneKernel kernel : sim::available_lane_kernels()) {
      CAPTURE(sim::to_string(kernel.target));
      CAPTURE(kernel.width);
      std::vector<sim::SimulationOutcome> lanes(sets.size());
      simulator.run_batch(sets, lanes, kernel);
      for (std::size_t i = 0; i < sets.size(); ++i) {
        CAPTURE(i);
        CHECK(same_bits(lanes[i].ev, scalar[i].ev));
        CHECK(lanes[i].steps == scalar[i].steps);
        CHECK(lanes[i].reason == scalar[i].reason);
        for (int j = 0; j < 6; ++j) {
          CHECK(same_bits(lanes[i].peak_torque_nm[j], scalar[i].peak_torque_nm[j]));
          CHECK(same_bits(lanes[i].saturated_fraction[j], scalar[i].saturated_fraction[j]));
        }
      }
    }
  }
}

TEST_CASE("servo loop: the ideal loop's settings change nothing, and each stage changes Ev") {
  sim::SimulationWorkspace ws;
  const double ideal = short_simulator({}).run({}, ws).ev;
  sim::ServoLoopConfig unlimited;  // explicit infinite limits: no limit
  unlimited.torque_limit_nm.fill(sim::ServoLoopConfig::kNoLimit);
  CHECK(same_bits(short_simulator(unlimited).run({}, ws).ev, ideal));
  sim::ServoLoopConfig counts;
  for (std::size_t j = 0; j < 6; ++j) {
    counts.counts_per_rad[j] = sim::kPuma560CountsPerDegree[j] * 180 / 3.141592653589793;
  }
  sim::ServoLoopConfig delayed;
  delayed.delay_periods = 1;
  sim::ServoLoopConfig difference;
  difference.velocity_estimate = sim::VelocityEstimate::Difference;
  for (const sim::ServoLoopConfig& servo : {counts, delayed, difference, noisy_puma()}) {
    const sim::SimulationOutcome out = short_simulator(servo).run({}, ws);
    CHECK_FALSE(out.diverged);
    CHECK_FALSE(same_bits(out.ev, ideal));
  }
}

TEST_CASE("servo loop: out-of-range settings are refused, naming the field") {
  const auto refused = [](const sim::ServoLoopConfig& servo) {
    try {
      (void)short_simulator(servo);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  sim::ServoLoopConfig s;
  s.counts_per_rad[2] = -1;
  CHECK(refused(s) ==
        "simulation.counts_per_rad[3]: expected a finite resolution >= 0 counts/rad (0: exact "
        "angles), found -1");
  s = {};
  s.noise_sigma_rad[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK(refused(s).rfind("simulation.noise_sigma_rad[1]: expected a finite standard deviation",
                         0) == 0);
  s = {};
  s.delay_periods = 1000;  // as long as the run
  CHECK(refused(s) ==
        "simulation.delay_periods: expected an integer in 0..64 (at most 64, and shorter than "
        "the run's 1000 servo steps), found 1000");
  s.delay_periods = -1;
  CHECK(refused(s).rfind("simulation.delay_periods:", 0) == 0);
  s = {};
  s.velocity_estimate = sim::VelocityEstimate::Filtered;
  s.velocity_cutoff_hz = 500;  // the Nyquist frequency of 1 ms
  CHECK(refused(s) ==
        "simulation.velocity_cutoff_hz: expected a cutoff in (0, 500) Hz, below the Nyquist "
        "frequency of the servo period, found 500");
  s.velocity_estimate = sim::VelocityEstimate::Difference;
  s.velocity_cutoff_hz = 50;
  CHECK(refused(s).rfind("simulation.velocity_cutoff_hz: expected 0 unless", 0) == 0);
  s = {};
  s.torque_limit_nm[4] = 0;
  CHECK(refused(s) == "simulation.torque_limit_nm[5]: expected a finite limit > 0 N m, found 0");
  s.torque_limit_nm[4] = -3;
  CHECK(refused(s).rfind("simulation.torque_limit_nm[5]:", 0) == 0);
}
