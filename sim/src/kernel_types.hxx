#pragma once
/// Plain data shared by the scalar simulator and the per-instruction-set lane translation units
/// (lanes_*.cpp). Deliberately free of Eigen and of any inline function (loop_enums.hpp holds
/// enumerations only): the lane units are
/// compiled with -mavx2 / -mavx512f, and an inline function they emitted could be picked by the
/// linker for the baseline code too (an ODR clash that would crash a plain x86-64 machine).
/// Everything with code lives in kernels.hxx, inside a namespace of its own per unit.

#include <cstddef>
#include <cstdint>

#include "vssga/sim/loop_enums.hpp"

namespace vssga::sim {
class RobotModel;
}

namespace vssga::sim::detail {

/// A RobotModel flattened into arrays of doubles for the templated kernels (the model stays
/// double and is broadcast to every lane). Built once per simulator.
struct KernelModel {
  double a[6], d[6], offset[6], cos_alpha[6], sin_alpha[6];
  TwistKind twist[6];
  double mass[6];
  double com[6][3];
  double inertia[6][3][3];  ///< [link][row][col], about the COM, frame-j axes
  bool inertia_is_diagonal[6];
  double inertia_diagonal[6][3];
  double p_star[6][3];
  double armature[6], viscous[6], coulomb_positive[6], coulomb_negative[6];
  double gravity[3];
  bool has_tool;
  double tool_rotation[3][3];
  double tool_position[3];
  double q_min[6], q_max[6];
};

/// `model` as the kernels read it (simulator.cpp).
[[nodiscard]] KernelModel flatten(const RobotModel& model);

/// The desired motion of one servo instant (the orientation is constant along the paths).
struct DesiredPoint {
  double position[3], velocity[3], acceleration[3];
};

/// The desired motion of servo step `step` computed on demand, for runs too long to tabulate
/// (`context`: the simulator).
using DesiredAtStep = void (*)(const void* context, std::size_t step, DesiredPoint& out);

/// The sensor noise of servo step `step` computed on demand (6 angles [rad]), for runs too
/// long to tabulate (`context`: the simulator).
using NoiseAtStep = void (*)(const void* context, std::size_t step, double* out);

/// The servo loop's stages (ServoLoopConfig, docs/METHOD.md section 4.1) as the kernels read
/// them. With `measure`, `velocity` Exact, no delay and no limits the loop is the ideal one.
struct ServoInputs {
  bool measure;  ///< counts or noise: the controller sees the measured angles, not q
  double counts_per_rad[6];  ///< 0: that joint's angle is not quantised
  bool has_noise;
  /// servo_steps x 6 noise angles [rad], or nullptr with has_noise: then noise_at gives them.
  const double* noise_rad;
  NoiseAtStep noise_at;
  const void* noise_context;
  VelocityEstimate velocity;
  double filter_gain;  ///< a = 1 - exp(-2 pi f_c T) of the Filtered estimate
  int delay_periods;
  bool limit_torque;
  double torque_limit_nm[6];  ///< +inf where a joint has none
};

/// The longest delay the kernels' ring of held torques takes (ServoLoopConfig::kMaxDelayPeriods).
inline constexpr int kMaxDelayPeriods = 64;

/// Everything one run needs besides the gains; owned by the Simulator, shared read-only.
struct RunInputs {
  const KernelModel* plant;
  const KernelModel* controller;
  /// servo_steps + 1 entries, or nullptr: then desired_at(desired_context, step, ...) gives
  /// them (the same values: both come from the trajectory at step * servo_period_s).
  const DesiredPoint* desired;
  DesiredAtStep desired_at;
  const void* desired_context;
  double orientation[3][3];     ///< desired orientation, [row][col]
  double initial_q[6];
  double servo_period_s;
  int substeps;
  Integrator integrator;
  FrictionMode plant_friction;
  ErrorMeasure error_measure;
  bool enforce_joint_limits;
  double divergence_bound_m;
  double min_reciprocal_condition;
  /// The plant's a, d, alpha and offsets are the controller's, bit for bit (same_kinematics):
  /// the controller's frames of a state serve the plant's first forward dynamics.
  bool shared_kinematics;
  std::size_t servo_steps;
  std::size_t steps_per_sample;
  ServoInputs servo;
};

/// The outcome of one lane, converted to SimulationOutcome by the simulator.
struct LaneOutcome {
  double error_sum, square_sum, max_error_m, max_excursion_rad, stop_time_s;
  double peak_torque_nm[6];   ///< largest |commanded torque| per joint, before the clip
  double saturated_steps[6];  ///< servo steps in which the clip acted, per joint
  std::size_t steps;
  int samples;
  DivergenceReason reason;
};

/// Gains of one lane: kv[6] then kp[6], as the GA's point.
inline constexpr std::size_t kGainValues = 12;

// The lane entry points, one per (instruction set, width) compiled; lanes_*.cpp. Each runs
// `width` gain sets (gains[k * 12 .. k * 12 + 12)) and writes out[0 .. width).
using LaneRunFunction = void (*)(const RunInputs&, const double* gains, LaneOutcome* out);
void run_lanes_sse2_2(const RunInputs&, const double*, LaneOutcome*);
void run_lanes_sse2_4(const RunInputs&, const double*, LaneOutcome*);
void run_lanes_avx2_4(const RunInputs&, const double*, LaneOutcome*);
void run_lanes_avx2_8(const RunInputs&, const double*, LaneOutcome*);
void run_lanes_avx512_8(const RunInputs&, const double*, LaneOutcome*);

}  // namespace vssga::sim::detail
