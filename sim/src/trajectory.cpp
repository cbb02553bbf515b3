#include "vssga/sim/trajectory.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "vssga/core/error.hpp"
#include "vssga/sim/sin_cos.hpp"

namespace vssga::sim {

using core::InputError;

Profile414::Profile414(double start_m, double end_m, double total_time_s, double ramp_time_s)
    : start_(start_m), end_(end_m), total_(total_time_s), ramp_(ramp_time_s) {
  if (!(total_time_s > 0) || !std::isfinite(total_time_s)) {
    throw InputError("trajectory.total_time_s", "a finite time > 0 s",
                     core::format_number(total_time_s));
  }
  if (!(ramp_time_s > 0) || !(2 * ramp_time_s <= total_time_s)) {
    throw InputError("trajectory.ramp_time_s",
                     fmt::format("a time in (0, total_time_s / 2] = (0, {}] s", total_time_s / 2),
                     core::format_number(ramp_time_s));
  }
  cruise_speed_ = (end_ - start_) / (total_ - ramp_);
  a3_ = cruise_speed_ / (ramp_ * ramp_);
  a4_ = -cruise_speed_ / (2 * ramp_ * ramp_ * ramp_);
}

ScalarMotion Profile414::ramp_up(double t) const noexcept {
  const double t2 = t * t;
  return {a3_ * t2 * t + a4_ * t2 * t2, 3 * a3_ * t2 + 4 * a4_ * t2 * t,
          6 * a3_ * t + 12 * a4_ * t2};
}

ScalarMotion Profile414::at(double t) const noexcept {
  if (t <= 0) return {start_, 0, 0};
  if (t >= total_) return {end_, 0, 0};
  if (t < ramp_) {
    const ScalarMotion m = ramp_up(t);
    return {start_ + m.position, m.velocity, m.acceleration};
  }
  if (t <= total_ - ramp_) {
    return {start_ + cruise_speed_ * (ramp_ / 2 + (t - ramp_)), cruise_speed_, 0};
  }
  const ScalarMotion m = ramp_up(total_ - t);  // mirror image of the ramp-up
  return {end_ - m.position, m.velocity, -m.acceleration};
}

void TrajectoryConfig::validate() const {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(start_m[i]))
      throw InputError("trajectory.start_m", "finite numbers", "a non-finite value");
    if (!std::isfinite(end_m[i]))
      throw InputError("trajectory.end_m", "finite numbers", "a non-finite value");
  }
  (void)Profile414(start_m.x(), end_m.x(), total_time_s, ramp_time_s);
  if (!(sample_period_s > 0) || !(sample_period_s <= total_time_s)) {
    throw InputError("trajectory.sample_period_s",
                     fmt::format("a period in (0, total_time_s = {}] s", total_time_s),
                     core::format_number(sample_period_s));
  }
  const double ratio = total_time_s / sample_period_s;
  // sample_count() is an int and the path check solves IK at every sample: bound the count.
  if (!(ratio <= kMaxSamples)) {
    throw InputError(
        "trajectory.sample_period_s",
        fmt::format("at most {} samples (total_time_s / sample_period_s)", kMaxSamples),
        fmt::format("{} ({:.3g} samples)", core::format_number(sample_period_s), ratio));
  }
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw InputError("trajectory.sample_period_s",
                     fmt::format("a divisor of total_time_s = {} s", total_time_s),
                     core::format_number(sample_period_s));
  }
  if (!std::isfinite(amplitude_m) || !(amplitude_m >= 0)) {
    throw InputError("trajectory.amplitude_m", "a finite amplitude >= 0 m",
                     core::format_number(amplitude_m));
  }
  if (!std::isfinite(wave_number_rad_per_m)) {
    throw InputError("trajectory.wave_number_rad_per_m", "a finite number",
                     core::format_number(wave_number_rad_per_m));
  }
  const double orthogonality = (orientation.transpose() * orientation - Matrix3::Identity()).norm();
  if (!(orthogonality < 1e-9) || !(std::abs(orientation.determinant() - 1) < 1e-9)) {
    throw InputError("trajectory.orientation", "a rotation matrix",
                     fmt::format("orthogonality error {}", orthogonality));
  }
}

int TrajectoryConfig::sample_count() const {
  return static_cast<int>(std::lround(total_time_s / sample_period_s));
}

TrajectoryConfig case_trajectory(int case_number) {
  constexpr double kPi = std::numbers::pi;
  TrajectoryConfig config;
  switch (case_number) {
    case 1:
      config.plane = PathPlane::XZ;
      config.wave_number_rad_per_m = 10 * kPi;
      break;
    case 2:
      config.plane = PathPlane::XZ;
      config.wave_number_rad_per_m = 20 * kPi;
      break;
    case 3:
      config.plane = PathPlane::XY;
      config.wave_number_rad_per_m = 10 * kPi;
      break;
    case 4:
      config.plane = PathPlane::XY;
      config.wave_number_rad_per_m = 20 * kPi;
      break;
    default:
      throw InputError("case", "a case number 1, 2, 3 or 4", std::to_string(case_number));
  }
  return config;
}

CaseTrajectory::CaseTrajectory(const TrajectoryConfig& config)
    : config_(config),
      profile_((config.validate(), config.start_m.x()), config.end_m.x(), config.total_time_s,
               config.ramp_time_s) {}

DesiredMotion CaseTrajectory::at(double t_s) const noexcept {
  const ScalarMotion x = profile_.at(t_s);
  const double x_total = config_.end_m.x() - config_.start_m.x();
  // Progress along the segment, for the coordinates that are not x (constant in the method).
  const double fraction = x_total != 0 ? (x.position - config_.start_m.x()) / x_total : 0.0;
  const double fraction_rate = x_total != 0 ? 1.0 / x_total : 0.0;
  const double u = config_.phase_reference == PhaseReference::Start
                       ? x.position - config_.start_m.x()
                       : x.position;
  const double k = config_.wave_number_rad_per_m;
  const double a = config_.amplitude_m;
  const SinCos phase = sin_cos(k * u);
  const double s = phase.sin;
  const double c = phase.cos;
  // Chain rule through x(t): d/dt A sin(k u) = A k cos(k u) xd, and so on.
  const double lateral = a * s;
  const double lateral_rate = a * k * c * x.velocity;
  const double lateral_accel = a * k * (c * x.acceleration - k * s * x.velocity * x.velocity);

  DesiredMotion m;
  const Vector3 delta = config_.end_m - config_.start_m;
  m.position_m = config_.start_m + fraction * delta;
  m.position_m.x() = x.position;
  m.velocity_mps = (fraction_rate * x.velocity) * delta;
  m.velocity_mps.x() = x.velocity;
  m.acceleration_mps2 = (fraction_rate * x.acceleration) * delta;
  m.acceleration_mps2.x() = x.acceleration;
  const int axis = config_.plane == PathPlane::XZ ? 2 : 1;
  m.position_m[axis] += lateral;
  m.velocity_mps[axis] += lateral_rate;
  m.acceleration_mps2[axis] += lateral_accel;
  m.orientation = config_.orientation;
  return m;
}

}  // namespace vssga::sim
