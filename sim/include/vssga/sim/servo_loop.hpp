#pragma once
/// What lies between the plant and the controller in a real servo loop (docs/METHOD.md
/// section 4.1): the measurement the controller computes from (sensor noise, encoder counts, a
/// velocity estimate), the computation delay, and the amplifiers' torque limits. The plant and
/// Ev are unchanged by it; with every field at its default the loop is the ideal one of the
/// publication, bit for bit.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "vssga/sim/loop_enums.hpp"

namespace vssga::sim {

struct ServoLoopConfig {
  static constexpr int kMaxDelayPeriods = 64;
  static constexpr double kNoLimit = std::numeric_limits<double>::infinity();

  /// Encoder resolution per joint, joint side [counts/rad]; 0 = exact angles. The measured
  /// angle is floor(q * c) / c: the count of lines passed (docs/METHOD.md section 4.1).
  std::array<double, 6> counts_per_rad{};
  VelocityEstimate velocity_estimate = VelocityEstimate::Exact;
  /// Cutoff of the Filtered estimate [Hz]; below the Nyquist frequency 1 / (2 T).
  double velocity_cutoff_hz = 0;
  /// Standard deviation of the Gaussian noise added to each measured angle [rad]; 0 = none.
  std::array<double, 6> noise_sigma_rad{};
  /// Seed of the noise: one sequence per (seed, servo step, joint), the same for every gain set
  /// of a run (common random numbers).
  std::uint64_t noise_seed = 0;
  /// The torque computed from the measurement of servo step n is applied over period n + d;
  /// the first d periods apply no torque.
  int delay_periods = 0;
  /// Amplifier limit per joint [N m]: the commanded torque is clipped to +-limit; kNoLimit
  /// (the default) for none.
  std::array<double, 6> torque_limit_nm{kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit};

  /// Whether any angle reaches the controller other than exact (counts or noise).
  [[nodiscard]] bool measures_angles() const noexcept;
  [[nodiscard]] bool has_noise() const noexcept;
  [[nodiscard]] bool has_torque_limits() const noexcept;
  /// Every field at its default: the ideal loop.
  [[nodiscard]] bool ideal() const noexcept;

  /// Range checks naming the field ("simulation.counts_per_rad[2]", ...): counts and sigmas
  /// finite and >= 0, a cutoff in (0, Nyquist) for Filtered, a delay in
  /// 0..min(kMaxDelayPeriods, servo_steps - 1), limits > 0 (kNoLimit allowed). Throws
  /// core::InputError.
  void validate(double servo_period_s, std::size_t servo_steps) const;
};

/// The PUMA 560 torque limits of Armstrong, Khatib and Burdick (1986), Table 7 [N m]: the
/// reference of peak_torque_ratio when a plant sets no limits.
inline constexpr std::array<double, 6> kPuma560MaxTorqueNm{97.6, 186.4, 89.4, 24.2, 20.1, 21.3};

/// The PUMA 560's joint-side encoder resolutions reported for its controller, in counts per
/// degree (joints 1-6); docs/METHOD.md section 4.1.
inline constexpr std::array<double, 6> kPuma560CountsPerDegree{173.92, 239.59, 149.18,
                                                               211.21, 199.79, 106.51};

/// The servo loop of the named plant "puma" (docs/METHOD.md section 4.1).
[[nodiscard]] ServoLoopConfig puma560_servo_loop();

/// The named servo loops of `simulation.plant`.
enum class ServoPlant {
  Ideal,  ///< exact sensing, no delay, no limits: the publication's loop (ServoLoopConfig{})
  Puma,   ///< the PUMA 560's encoders, difference velocity, one period of delay, torque limits
};

/// The loop a plant name stands for.
[[nodiscard]] ServoLoopConfig servo_loop_of(ServoPlant plant);

}  // namespace vssga::sim
