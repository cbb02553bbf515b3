#include "vssga/sim/servo_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vssga/core/error.hpp"

namespace vssga::sim {
namespace {

using core::InputError;

bool any_positive(const std::array<double, 6>& values) {
  return std::any_of(values.begin(), values.end(), [](double v) { return v > 0; });
}

/// A per-joint value: finite and >= 0 (0 switches the joint's stage off).
void check_per_joint(const std::array<double, 6>& values, const char* field, const char* what) {
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (!(values[j] >= 0) || !std::isfinite(values[j])) {
      throw InputError(fmt::format("{}[{}]", field, j + 1), what, core::format_number(values[j]));
    }
  }
}

}  // namespace

bool ServoLoopConfig::measures_angles() const noexcept {
  return any_positive(counts_per_rad) || has_noise();
}

bool ServoLoopConfig::has_noise() const noexcept {
  return any_positive(noise_sigma_rad);
}

bool ServoLoopConfig::has_torque_limits() const noexcept {
  return std::any_of(torque_limit_nm.begin(), torque_limit_nm.end(),
                     [](double limit) { return limit != kNoLimit; });
}

bool ServoLoopConfig::ideal() const noexcept {
  return !measures_angles() && velocity_estimate == VelocityEstimate::Exact && delay_periods == 0 &&
         !has_torque_limits();
}

void ServoLoopConfig::validate(double servo_period_s, std::size_t servo_steps) const {
  check_per_joint(counts_per_rad, "simulation.counts_per_rad",
                  "a finite resolution >= 0 counts/rad (0: exact angles)");
  check_per_joint(noise_sigma_rad, "simulation.noise_sigma_rad",
                  "a finite standard deviation >= 0 rad (0: no noise)");
  const double nyquist_hz = 0.5 / servo_period_s;
  if (velocity_estimate == VelocityEstimate::Filtered) {
    if (!(velocity_cutoff_hz > 0) || !(velocity_cutoff_hz < nyquist_hz)) {
      throw InputError(
          "simulation.velocity_cutoff_hz",
          fmt::format("a cutoff in (0, {}) Hz, below the Nyquist frequency of the servo period",
                      core::format_number(nyquist_hz)),
          core::format_number(velocity_cutoff_hz));
    }
  } else if (velocity_cutoff_hz != 0) {
    throw InputError("simulation.velocity_cutoff_hz",
                     "0 unless simulation.velocity_estimate is \"filtered\"",
                     core::format_number(velocity_cutoff_hz));
  }
  const std::size_t longest =
      std::min<std::size_t>(kMaxDelayPeriods, servo_steps > 0 ? servo_steps - 1 : 0);
  if (delay_periods < 0 || static_cast<std::size_t>(delay_periods) > longest) {
    throw InputError("simulation.delay_periods",
                     fmt::format("an integer in 0..{} (at most {}, and shorter than the run's {} "
                                 "servo steps)",
                                 longest, kMaxDelayPeriods, servo_steps),
                     std::to_string(delay_periods));
  }
  for (std::size_t j = 0; j < torque_limit_nm.size(); ++j) {
    const double limit = torque_limit_nm[j];
    if (limit == kNoLimit) continue;
    if (!(limit > 0) || !std::isfinite(limit)) {
      throw InputError(fmt::format("simulation.torque_limit_nm[{}]", j + 1),
                       "a finite limit > 0 N m", core::format_number(limit));
    }
  }
}

ServoLoopConfig puma560_servo_loop() {
  ServoLoopConfig loop;
  for (std::size_t j = 0; j < 6; ++j) {
    loop.counts_per_rad[j] = kPuma560CountsPerDegree[j] * 180 / std::numbers::pi;
  }
  loop.velocity_estimate = VelocityEstimate::Difference;
  loop.delay_periods = 1;
  loop.torque_limit_nm = kPuma560MaxTorqueNm;
  return loop;
}

ServoLoopConfig servo_loop_of(ServoPlant plant) {
  return plant == ServoPlant::Puma ? puma560_servo_loop() : ServoLoopConfig{};
}

}  // namespace vssga::sim
