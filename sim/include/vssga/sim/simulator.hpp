#pragma once
/// The closed-loop simulation of docs/METHOD.md section 4 and the fitness Ev of section 5.
///
/// A servo loop at a fixed period holds the controller's torque over each period while the
/// plant (its own RobotModel, with friction) is integrated by RK4 or semi-implicit Euler with
/// optional sub-steps. The error is sampled every sample period. Divergence is an outcome,
/// never an exception and never NaN.

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "vssga/sim/controller.hpp"
#include "vssga/sim/inverse_kinematics.hpp"
#include "vssga/sim/loop_enums.hpp"
#include "vssga/sim/servo_loop.hpp"
#include "vssga/sim/trajectory.hpp"

namespace vssga::sim {

[[nodiscard]] const char* to_string(DivergenceReason reason) noexcept;

struct SimulationConfig {
  /// Upper bound on total_time_s / servo_period_s * substeps (validate()).
  static constexpr double kMaxIntegratorSteps = 1e7;
  static constexpr int kMaxSubsteps = 1000;

  double servo_period_s = 1e-3;  ///< control period; the torque is held over it
  int substeps = 1;              ///< integrator steps per servo period
  Integrator integrator = Integrator::Rk4;
  FrictionMode plant_friction = FrictionMode::Full;
  ArmConfiguration initial_configuration{};  ///< "run": right arm, elbow up, no flip
  bool enforce_joint_limits = false;
  double divergence_bound_m = 0.1;    ///< position error that ends a run as diverged
  double max_condition_number = 1e8;  ///< of J (1-norm estimate); above it: diverged
  double penalty = 1e3;               ///< Ev of a diverged run
  ErrorMeasure error_measure = ErrorMeasure::Position;
  /// Measurement, delay and torque limits between plant and controller; ideal by default.
  ServoLoopConfig servo{};

  /// Range checks with the field name, including that the servo period divides the sample
  /// period of `trajectory`, that a run has at most kMaxIntegratorSteps integrator steps, and
  /// the servo loop's fields (ServoLoopConfig::validate). Throws core::InputError.
  void validate(const TrajectoryConfig& trajectory) const;
};

struct SimulationOutcome {
  double ev = 0;           ///< sqrt(sum_k ||e(k)||), or the penalty when diverged
  double max_error_m = 0;  ///< largest sampled position error norm
  double rms_error_m = 0;  ///< RMS of the sampled position error norms
  bool diverged = false;
  DivergenceReason reason = DivergenceReason::None;
  double stop_time_s = 0;                    ///< time reached (the total time unless diverged)
  std::size_t steps = 0;                     ///< servo steps run
  int samples = 0;                           ///< error samples taken
  double max_joint_limit_excursion_rad = 0;  ///< largest excursion beyond a limit (mod 2 pi)
  /// Per joint: the largest |torque| the controller commanded, before any clip [N m].
  std::array<double, 6> peak_torque_nm{};
  /// Per joint: peak_torque_nm over the torque limit (the PUMA 560's, kPuma560MaxTorqueNm,
  /// where the loop sets none).
  std::array<double, 6> peak_torque_ratio{};
  /// Per joint: the fraction of the servo steps run in which the torque limit clipped.
  std::array<double, 6> saturated_fraction{};
};

/// One recorded instant (t = 0 and every sample, or every servo step): the plant's true state
/// at t_s and what the servo loop did over the period that ends at t_s.
struct TraceSample {
  double t_s;
  Vector3 desired_m;
  Vector3 actual_m;
  JointVector q, qd;
  JointVector tau;            ///< the torque applied over the period that ends at t_s (0 at t = 0)
  JointVector q_measured;     ///< the angles the controller computed from (at t = 0: step 0's)
  JointVector qd_estimated;   ///< the velocity it computed from (the plant's when exact)
  JointVector tau_commanded;  ///< what it commanded, before the clip and the delay [N m]
};

/// Receives the full record when a caller asks for it (plots, CSV).
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void record(const TraceSample& sample) = 0;
  /// Record t = 0 and every n-th servo step (n = 1: every step); 0 (the default): t = 0 and
  /// the error samples.
  [[nodiscard]] virtual std::size_t record_every_steps() const { return 0; }
};

/// Which instruction set runs the lanes of Simulator::run_batch.
enum class SimdTarget { Scalar, Sse2, Avx2, Avx512 };

[[nodiscard]] const char* to_string(SimdTarget target) noexcept;

/// A compiled variant of the simulation kernels: `width` gain sets per call on `target`
/// (width 1 with SimdTarget::Scalar is the scalar path). Every variant gives each gain set
/// the outcome of Simulator::run bit for bit.
struct LaneKernel {
  SimdTarget target = SimdTarget::Scalar;
  int width = 1;
  friend bool operator==(const LaneKernel&, const LaneKernel&) = default;
};

/// The variants this machine can run (CPU checked at run time), the scalar one first.
[[nodiscard]] std::vector<LaneKernel> available_lane_kernels();

/// The variant for a lanes setting: 0 = automatic (the widest instruction set of this
/// machine at its register width: 8 lanes on AVX-512, 4 on AVX2, 2 on SSE2), 1 = scalar,
/// 2, 4 or 8 = that width on the widest instruction set that has it. Throws core::InputError
/// naming `field` for another value, and for a width this machine cannot run (listing those it
/// can).
[[nodiscard]] LaneKernel lane_kernel_for(int lanes, std::string_view field = "lanes");

/// All mutable state of one simulation: the scratch of the closed loop's kernels (the
/// trigonometry, frames, mass matrix and factors, the Jacobian and its LU of the controller and
/// of the plant), kept as bytes so that the kernels' types stay out of this header. Reuse one
/// per thread; a dirty one gives the same results as a fresh one.
struct SimulationWorkspace {
  static constexpr std::size_t kScratchBytes = 16384;
  static constexpr std::size_t kScratchAlignment = 64;
  SimulationWorkspace() noexcept;
  alignas(kScratchAlignment) unsigned char scratch[kScratchBytes];
};

class Simulator {
 public:
  /// Validates everything and solves the initial state by IK. Refuses (core::InputError,
  /// field "trajectory") a path that leaves the workspace, passes a singularity, or changes
  /// configuration, naming the time and pose where it fails.
  Simulator(RobotModel plant, RobotModel controller_model, TrajectoryConfig trajectory,
            SimulationConfig config);

  /// Runs one closed-loop simulation with `gains`: the templated loop of sim/src/kernels.hxx
  /// in its double instantiation (one source for this path and the lanes). Allocates nothing
  /// (the trace sink aside); thread-safe on distinct workspaces.
  [[nodiscard]] SimulationOutcome run(const Gains& gains, SimulationWorkspace& ws,
                                      TraceSink* trace = nullptr) const;

  /// Runs gains.size() gain sets, `kernel.width` at a time in SIMD lanes (the last chunk
  /// padded with copies of its last set), writing outcome i to out[i]; outcome i equals
  /// run(gains[i]) bit for bit whatever the kernel (the same loop on Lane<L>; the tests hold
  /// the kernels' kinematics and dynamics, and the whole loop, to the Eigen-based functions
  /// of kinematics.hpp, dynamics.hpp and controller.hpp). Allocates nothing; thread-safe.
  /// Precondition: out.size() == gains.size(), `kernel` one of available_lane_kernels().
  void run_batch(std::span<const Gains> gains, std::span<SimulationOutcome> out,
                 LaneKernel kernel) const;

  [[nodiscard]] const JointVector& initial_q() const noexcept { return initial_q_; }
  [[nodiscard]] std::size_t servo_steps() const noexcept { return servo_steps_; }
  [[nodiscard]] const SimulationConfig& config() const noexcept { return config_; }
  [[nodiscard]] const CaseTrajectory& trajectory() const noexcept { return trajectory_; }
  [[nodiscard]] const RobotModel& plant() const noexcept { return plant_; }
  /// Servo steps below which the desired motion of every step is tabulated at construction
  /// (72 bytes a step: 0.36 MB for the method's 5000); longer runs compute it per step (the
  /// same values, slower).
  static constexpr std::size_t kMaxTabulatedSteps = std::size_t{1} << 18;

  /// The desired motion at servo instant t = step * servo_period_s, step = 0..servo_steps():
  /// exactly `trajectory().at(step * servo_period_s)`. Read from a table computed once per
  /// simulator and shared read-only by every run, lane and thread.
  [[nodiscard]] DesiredMotion desired_at_step(std::size_t step) const noexcept;

  /// The sensor noise added to the angles measured at servo step `step` [rad] (zeros without
  /// noise): the same for every gain set, lane and thread (common random numbers).
  [[nodiscard]] std::array<double, 6> measurement_noise_rad(std::size_t step) const;

 private:
  void check_path() const;

  RobotModel plant_;
  RobotModel controller_model_;  ///< the controller's own (friction-free) model of the arm
  CaseTrajectory trajectory_;
  SimulationConfig config_;
  JointVector initial_q_;
  std::size_t servo_steps_ = 0;
  std::size_t steps_per_sample_ = 0;
  /// True when the plant's and the controller's a, d, alpha, joint offsets and tool are the
  /// same bits (as with the model errors of issue 7, which change masses and inertias only):
  /// the controller's link frames of a state are then the plant's too, and the first forward
  /// dynamics of a servo period reuses them instead of computing the trig and frames again.
  bool shared_kinematics_ = false;
  std::array<double, 6> torque_reference_nm_{};  ///< the denominators of peak_torque_ratio
  struct Kernels;  // flattened models and desired table of the templated kernels
  std::shared_ptr<const Kernels> kernels_;
};

}  // namespace vssga::sim
