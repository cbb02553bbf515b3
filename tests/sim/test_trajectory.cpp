// The 4-1-4 profile and the four case paths of docs/METHOD.md section 3.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "vssga/core/error.hpp"
#include "vssga/sim/trajectory.hpp"

using namespace vssga;

TEST_CASE("profile 4-1-4: ends, cruise speed, continuity, rest at both ends") {
  const sim::Profile414 p(0.28, 0.78, 5.0, 1.0);
  CHECK(p.at(0).position == 0.28);
  CHECK(p.at(5).position == doctest::Approx(0.78).epsilon(1e-15));
  CHECK(p.cruise_speed_mps() == doctest::Approx(0.125).epsilon(1e-15));
  CHECK(p.at(2.5).velocity == doctest::Approx(0.125).epsilon(1e-15));
  for (const double t : {0.0, 5.0}) {
    CHECK(std::abs(p.at(t).velocity) < 1e-15);
    CHECK(std::abs(p.at(t).acceleration) < 1e-15);
  }
  constexpr double eps = 1e-9;
  for (const double t : {1.0, 4.0}) {
    const sim::ScalarMotion before = p.at(t - eps), after = p.at(t + eps);
    CHECK(std::abs(after.position - before.position) < 1e-9);
    CHECK(std::abs(after.velocity - before.velocity) < 1e-8);
    CHECK(std::abs(after.acceleration - before.acceleration) < 1e-7);
  }
  // Near the ends the motion starts from rest: tiny velocity and acceleration.
  CHECK(std::abs(p.at(1e-6).velocity) < 1e-9);
  CHECK(std::abs(p.at(5 - 1e-6).acceleration) < 1e-5);
}

TEST_CASE("profile 4-1-4: analytic derivatives match finite differences") {
  const sim::Profile414 p(0.28, 0.78, 5.0, 1.0);
  constexpr double h = 1e-6;
  for (double t = 0.013; t < 5.0; t += 0.0917) {
    const sim::ScalarMotion m = p.at(t);
    CHECK(std::abs((p.at(t + h).position - p.at(t - h).position) / (2 * h) - m.velocity) < 1e-8);
    CHECK(std::abs((p.at(t + h).velocity - p.at(t - h).velocity) / (2 * h) - m.acceleration) <
          1e-7);
  }
}

TEST_CASE("case paths match the case formulas and their derivatives") {
  constexpr double kPi = std::numbers::pi;
  for (int c = 1; c <= 4; ++c) {
    const sim::CaseTrajectory trajectory(sim::case_trajectory(c));
    const double k = (c % 2 == 1 ? 10 : 20) * kPi;
    const int lateral = c <= 2 ? 2 : 1;
    const int constant_axis = c <= 2 ? 1 : 2;
    const double constant_value = c <= 2 ? -0.15 : 0.0;
    const double lateral_offset = c <= 2 ? 0.0 : -0.15;
    constexpr double h = 1e-6;
    for (double t = 0.0; t <= 5.0; t += 0.05) {
      const sim::DesiredMotion m = trajectory.at(t);
      const double u = m.position_m.x() - 0.28;
      CHECK(m.position_m[lateral] ==
            doctest::Approx(0.1 * std::sin(k * u) + lateral_offset).epsilon(1e-14));
      CHECK(m.position_m[constant_axis] == doctest::Approx(constant_value).epsilon(1e-14));
      if (t > h && t < 5.0 - h) {
        const sim::Vector3 fd_velocity =
            (trajectory.at(t + h).position_m - trajectory.at(t - h).position_m) / (2 * h);
        const sim::Vector3 fd_accel =
            (trajectory.at(t + h).velocity_mps - trajectory.at(t - h).velocity_mps) / (2 * h);
        CHECK((fd_velocity - m.velocity_mps).norm() < 1e-7);
        CHECK((fd_accel - m.acceleration_mps2).norm() < 1e-6);
      }
    }
    // Both stated end poses are met.
    CHECK((trajectory.at(0).position_m - sim::Vector3(0.28, -0.15, 0)).norm() < 1e-15);
    CHECK((trajectory.at(5).position_m - sim::Vector3(0.78, -0.15, 0)).norm() < 1e-12);
  }
}

TEST_CASE("trajectory configuration: bad fields are named") {
  sim::TrajectoryConfig config;
  config.sample_period_s = 0.003;
  CHECK_THROWS_WITH_AS(
      config.validate(),
      "trajectory.sample_period_s: expected a divisor of total_time_s = 5 s, found 0.003",
      core::InputError);
  config = {};
  config.ramp_time_s = 3;
  CHECK_THROWS_WITH_AS(
      config.validate(),
      "trajectory.ramp_time_s: expected a time in (0, total_time_s / 2] = (0, 2.5] s, found 3",
      core::InputError);
  CHECK_THROWS_WITH_AS((void)sim::case_trajectory(5),
                       "case: expected a case number 1, 2, 3 or 4, found 5", core::InputError);
}
