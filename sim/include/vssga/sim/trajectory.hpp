#pragma once
/// Desired Cartesian trajectories of the method (docs/METHOD.md section 3): a 4-1-4 profile
/// along x and a sine path in the x-z or x-y plane, with analytic velocity and acceleration and
/// a constant orientation. Pure functions of time; immutable after construction.

#include "vssga/sim/types.hpp"

namespace vssga::sim {

/// Position, velocity and acceleration of a scalar motion at one time.
struct ScalarMotion {
  double position;      ///< [m]
  double velocity;      ///< [m/s]
  double acceleration;  ///< [m/s^2]
};

/// The 4-1-4 profile: a quartic from rest to the cruise speed V over the ramp time (zero
/// acceleration at both ends of the ramp), constant V, then the mirror-image quartic to rest.
/// Position, velocity and acceleration are continuous; V = distance / (total - ramp).
class Profile414 {
 public:
  /// Throws core::InputError for total_time_s <= 0, ramp_time_s <= 0 or 2 ramp > total.
  Profile414(double start_m, double end_m, double total_time_s, double ramp_time_s);

  /// The motion at time t [s]; before 0 the start at rest, after the total time the end at rest.
  [[nodiscard]] ScalarMotion at(double t_s) const noexcept;
  [[nodiscard]] double cruise_speed_mps() const noexcept { return cruise_speed_; }

 private:
  double start_, end_, total_, ramp_, cruise_speed_;
  double a3_, a4_;  // ramp quartic x = a3 t^3 + a4 t^4 (from rest, zero acceleration at ramp)
  [[nodiscard]] ScalarMotion ramp_up(double t) const noexcept;
};

enum class PathPlane { XZ, XY };
/// Where the sine phase is measured from: the start pose (u = x - x_init, the default, which
/// meets both stated end poses) or the base origin (u = x, as the publication prints it).
enum class PhaseReference { Start, Origin };

/// Every number of the method's section 3, with its defaults (case 1).
struct TrajectoryConfig {
  /// Upper bound on total_time_s / sample_period_s (validate()).
  static constexpr double kMaxSamples = 1e5;

  Vector3 start_m{0.28, -0.15, 0.0};
  Vector3 end_m{0.78, -0.15, 0.0};
  double total_time_s = 5.0;
  double ramp_time_s = 1.0;
  double sample_period_s = 0.01;
  double amplitude_m = 0.1;
  double wave_number_rad_per_m = 10.0 * 3.141592653589793;  ///< 10 pi (cases 1, 3) or 20 pi
  PathPlane plane = PathPlane::XZ;
  PhaseReference phase_reference = PhaseReference::Start;
  Matrix3 orientation = (Matrix3() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();  ///< Ry(pi/2)

  /// Range checks with the field name; throws core::InputError.
  void validate() const;
  /// Number of error samples, total / sample period (an integer, checked by validate()).
  [[nodiscard]] int sample_count() const;
};

/// The method's cases 1-4 (throws core::InputError for another number).
[[nodiscard]] TrajectoryConfig case_trajectory(int case_number);

/// Desired pose and its derivatives at one time, base frame.
struct DesiredMotion {
  Vector3 position_m;
  Vector3 velocity_mps;
  Vector3 acceleration_mps2;
  Matrix3 orientation;  ///< constant along these paths: zero angular velocity/acceleration
};

/// A trajectory: the profile along x plus the sine lateral motion.
class CaseTrajectory {
 public:
  explicit CaseTrajectory(const TrajectoryConfig& config);
  [[nodiscard]] DesiredMotion at(double t_s) const noexcept;
  [[nodiscard]] const TrajectoryConfig& config() const noexcept { return config_; }

 private:
  TrajectoryConfig config_;
  Profile414 profile_;
};

}  // namespace vssga::sim
