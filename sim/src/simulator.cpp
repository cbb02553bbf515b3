#include "vssga/sim/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <new>
#include <numbers>
#include <string_view>
#include <type_traits>
#include <utility>

#include "kernel_types.hxx"
#include "vssga/core/error.hpp"
#include "vssga/core/rng_streams.hpp"
#define VSSGA_KERNEL_NS scalar_kernels
#include "kernels.hxx"
#undef VSSGA_KERNEL_NS

namespace vssga::sim {

struct Simulator::Kernels {
  detail::KernelModel plant{}, controller{};
  std::vector<detail::DesiredPoint> desired;
  std::vector<double> noise_rad;  ///< servo_steps x 6, when the loop has noise
  detail::RunInputs inputs{};
};

namespace detail {

KernelModel flatten(const RobotModel& model) {
  KernelModel k{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const LinkParameters& link = model.link(j);
    k.a[j] = link.a_m;
    k.d[j] = link.d_m;
    k.offset[j] = link.offset_rad;
    k.cos_alpha[j] = model.cos_alpha(j);
    k.sin_alpha[j] = model.sin_alpha(j);
    k.twist[j] = model.twist(j);
    k.mass[j] = link.mass_kg;
    for (int r = 0; r < 3; ++r) {
      k.com[j][r] = link.com_m[r];
      k.inertia_diagonal[j][r] = model.inertia_diagonal(j)[r];
      k.p_star[j][r] = model.origin_in_child(j)[r];
      for (int c = 0; c < 3; ++c) k.inertia[j][r][c] = link.inertia_kgm2(r, c);
    }
    k.inertia_is_diagonal[j] = model.inertia_is_diagonal(j);
    const JointActuator& act = model.actuator(j);
    k.armature[j] = act.armature_kgm2;
    k.viscous[j] = act.viscous_nms;
    k.coulomb_positive[j] = act.coulomb_positive_nm;
    k.coulomb_negative[j] = act.coulomb_negative_nm;
    k.q_min[j] = link.q_min_rad;
    k.q_max[j] = link.q_max_rad;
  }
  for (int r = 0; r < 3; ++r) {
    k.gravity[r] = model.gravity_mps2()[r];
    k.tool_position[r] = model.tool()(r, 3);
    for (int c = 0; c < 3; ++c) k.tool_rotation[r][c] = model.tool()(r, c);
  }
  k.has_tool = model.has_tool();
  return k;
}

}  // namespace detail

namespace {

/// Whether two models' forward kinematics give the same bits: the same a, d, offsets, twists
/// and tool. (The dynamics read no tool frame today; comparing it too keeps the reuse safe if
/// one ever does.)
bool same_kinematics(const detail::KernelModel& x, const detail::KernelModel& y) noexcept {
  // Bit patterns, not ==: -0.0 and 0.0 compare equal but may round differently downstream.
  const auto same = [](const auto& u, const auto& v) {
    static_assert(sizeof(u) == sizeof(v));
    return std::memcmp(&u, &v, sizeof(u)) == 0;
  };
  return same(x.a, y.a) && same(x.d, y.d) && same(x.offset, y.offset) &&
         same(x.cos_alpha, y.cos_alpha) && same(x.sin_alpha, y.sin_alpha) &&
         same(x.twist, y.twist) && x.has_tool == y.has_tool &&
         same(x.tool_rotation, y.tool_rotation) && same(x.tool_position, y.tool_position);
}

using core::InputError;

/// The desired motion at t = step * period as the kernels read it: the table's entries and a
/// long run's per-step values come from here, so both are the same numbers.
detail::DesiredPoint desired_point_at(const CaseTrajectory& trajectory, double period_s,
                                      std::size_t step) {
  const DesiredMotion m = trajectory.at(static_cast<double>(step) * period_s);
  detail::DesiredPoint point;
  for (int i = 0; i < 3; ++i) {
    point.position[i] = m.position_m[i];
    point.velocity[i] = m.velocity_mps[i];
    point.acceleration[i] = m.acceleration_mps2[i];
  }
  return point;
}

/// The stream purpose of the sensor noise (core::RngStreams under simulation.noise_seed).
constexpr std::uint64_t kNoisePurpose = 0x6e6f697365;  // "noise"

/// The noise of servo step `step`: sigma_j times a standard normal draw keyed by (step, j).
void sensor_noise(const ServoLoopConfig& servo, std::size_t step, double* out) {
  const core::RngStreams streams(servo.noise_seed);
  for (std::size_t j = 0; j < 6; ++j) {
    out[j] =
        servo.noise_sigma_rad[j] == 0
            ? 0.0
            : servo.noise_sigma_rad[j] * streams.stream(kNoisePurpose, step, j).standard_normal();
  }
}

/// The servo loop's stages as the kernels read them (the noise table is filled by the caller).
detail::ServoInputs servo_inputs(const ServoLoopConfig& servo, double period_s) {
  detail::ServoInputs in{};
  in.measure = servo.measures_angles();
  in.has_noise = servo.has_noise();
  for (std::size_t j = 0; j < 6; ++j) {
    in.counts_per_rad[j] = servo.counts_per_rad[j];
    in.torque_limit_nm[j] = servo.torque_limit_nm[j];
  }
  in.velocity = servo.velocity_estimate;
  in.filter_gain = servo.velocity_estimate == VelocityEstimate::Filtered
                       ? -std::expm1(-2 * std::numbers::pi * servo.velocity_cutoff_hz * period_s)
                       : 0.0;
  in.delay_periods = servo.delay_periods;
  in.limit_torque = servo.has_torque_limits();
  return in;
}

Matrix4 pose_of(const DesiredMotion& m) {
  Matrix4 pose = Matrix4::Identity();
  pose.topLeftCorner<3, 3>() = m.orientation;
  pose.block<3, 1>(0, 3) = m.position_m;
  return pose;
}

}  // namespace

const char* to_string(DivergenceReason reason) noexcept {
  switch (reason) {
    case DivergenceReason::None:
      return "none";
    case DivergenceReason::NonFiniteState:
      return "non-finite state";
    case DivergenceReason::ErrorBound:
      return "position error above the bound";
    case DivergenceReason::SingularJacobian:
      return "near-singular Jacobian";
    case DivergenceReason::JointLimit:
      return "joint limit";
  }
  return "unknown";
}

void SimulationConfig::validate(const TrajectoryConfig& trajectory) const {
  trajectory.validate();
  if (!(servo_period_s > 0) || !std::isfinite(servo_period_s)) {
    throw InputError("simulation.servo_period_s", "a finite period > 0 s",
                     core::format_number(servo_period_s));
  }
  const double ratio = trajectory.sample_period_s / servo_period_s;
  if (!(ratio >= 1) || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw InputError(
        "simulation.servo_period_s",
        fmt::format("a period that divides the sample period {} s", trajectory.sample_period_s),
        core::format_number(servo_period_s));
  }
  if (substeps < 1 || substeps > kMaxSubsteps) {
    throw InputError("simulation.substeps", fmt::format("an integer in 1..{}", kMaxSubsteps),
                     std::to_string(substeps));
  }
  // A bound on the work of one run, so a typo (1e-9 for 1e-3) is refused instead of running
  // for days: 10^7 integrator steps is 2000 times the method's run and about a minute of CPU.
  const double integrator_steps = trajectory.total_time_s / servo_period_s * substeps;
  if (!(integrator_steps <= kMaxIntegratorSteps)) {
    throw InputError(
        "simulation.servo_period_s",
        fmt::format("at most {} integrator steps per run (total_time_s / "
                    "servo_period_s * substeps)",
                    kMaxIntegratorSteps),
        fmt::format("{} ({:.3g} steps)", core::format_number(servo_period_s), integrator_steps));
  }
  if (!(divergence_bound_m > 0) || !std::isfinite(divergence_bound_m)) {
    throw InputError("simulation.divergence_bound_m", "a finite bound > 0 m",
                     core::format_number(divergence_bound_m));
  }
  if (!(max_condition_number > 1) || !std::isfinite(max_condition_number)) {
    throw InputError("simulation.max_condition_number", "a finite bound > 1",
                     core::format_number(max_condition_number));
  }
  if (!(penalty > 0) || !std::isfinite(penalty)) {
    throw InputError("simulation.penalty", "a finite penalty > 0", core::format_number(penalty));
  }
  const auto servo_steps =
      static_cast<std::size_t>(static_cast<double>(trajectory.sample_count()) * std::round(ratio));
  servo.validate(servo_period_s, servo_steps);
}

Simulator::Simulator(RobotModel plant, RobotModel controller_model, TrajectoryConfig trajectory,
                     SimulationConfig config)
    : plant_(std::move(plant)),
      controller_model_((config.validate(trajectory), std::move(controller_model))),
      trajectory_(trajectory),
      config_(config) {
  const std::size_t samples = static_cast<std::size_t>(trajectory.sample_count());
  steps_per_sample_ =
      static_cast<std::size_t>(std::lround(trajectory.sample_period_s / config.servo_period_s));
  servo_steps_ = samples * steps_per_sample_;
  try {
    initial_q_ =
        inverse_kinematics(plant_, pose_of(trajectory_.at(0.0)), config.initial_configuration);
  } catch (const InputError& e) {
    if (e.field() != "pose") throw;  // e.g. "robot": an arm the solver does not handle
    const Vector3 p = trajectory_.at(0.0).position_m;
    throw InputError("trajectory", "a start pose the arm can reach",
                     fmt::format("t = 0 s, position ({:.4f}, {:.4f}, {:.4f}) m unreachable ({})",
                                 p.x(), p.y(), p.z(), e.what()));
  }
  check_path();
  auto kernels = std::make_shared<Kernels>();
  kernels->plant = detail::flatten(plant_);
  kernels->controller = detail::flatten(controller_model_);
  // Measured angles are not the plant's: its frames must then be its own.
  shared_kinematics_ =
      same_kinematics(kernels->plant, kernels->controller) && !config.servo.measures_angles();
  for (std::size_t j = 0; j < 6; ++j) {
    torque_reference_nm_[j] = config.servo.torque_limit_nm[j] == ServoLoopConfig::kNoLimit
                                  ? kPuma560MaxTorqueNm[j]
                                  : config.servo.torque_limit_nm[j];
  }
  detail::RunInputs& in = kernels->inputs;
  in.plant = &kernels->plant;
  in.controller = &kernels->controller;
  // The same times as the step loop of run() (step * period), so the table holds
  // exactly the values a per-step trajectory_.at(t) gives.
  if (servo_steps_ < kMaxTabulatedSteps) {
    kernels->desired.resize(servo_steps_ + 1);
    for (std::size_t step = 0; step <= servo_steps_; ++step) {
      kernels->desired[step] = desired_point_at(trajectory_, config.servo_period_s, step);
    }
  }
  // An empty table (a run too long to tabulate): the kernels ask desired_at_step instead.
  in.desired = kernels->desired.empty() ? nullptr : kernels->desired.data();
  in.desired_at = [](const void* context, std::size_t step, detail::DesiredPoint& point) {
    const auto& simulator = *static_cast<const Simulator*>(context);
    point = desired_point_at(simulator.trajectory_, simulator.config_.servo_period_s, step);
  };
  in.desired_context = this;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.orientation[r][c] = trajectory_.config().orientation(r, c);
  for (int i = 0; i < 6; ++i) in.initial_q[i] = initial_q_[i];
  in.servo_period_s = config.servo_period_s;
  in.substeps = config.substeps;
  in.integrator = config.integrator;
  in.plant_friction = config.plant_friction;
  in.error_measure = config.error_measure;
  in.enforce_joint_limits = config.enforce_joint_limits;
  in.divergence_bound_m = config.divergence_bound_m;
  in.min_reciprocal_condition = 1.0 / config.max_condition_number;  // as the controller's
  in.shared_kinematics = shared_kinematics_;
  in.servo_steps = servo_steps_;
  in.steps_per_sample = steps_per_sample_;
  in.servo = servo_inputs(config.servo, config.servo_period_s);
  if (in.servo.has_noise) {
    // Common random numbers: one table for every gain set, lane and thread of this simulator.
    if (servo_steps_ < kMaxTabulatedSteps) {
      kernels->noise_rad.resize(6 * servo_steps_);
      for (std::size_t step = 0; step < servo_steps_; ++step) {
        sensor_noise(config.servo, step, kernels->noise_rad.data() + 6 * step);
      }
      in.servo.noise_rad = kernels->noise_rad.data();
    }
    in.servo.noise_at = [](const void* context, std::size_t step, double* out) {
      sensor_noise(static_cast<const Simulator*>(context)->config_.servo, step, out);
    };
    in.servo.noise_context = this;
  }
  kernels_ = std::move(kernels);
}

void Simulator::check_path() const {
  // Solve IK along the whole path at every sample: a pose out of reach, a Jacobian near a
  // singularity, or a jump in the solution (a configuration change) refuses the trajectory.
  const TrajectoryConfig& tc = trajectory_.config();
  const int samples = tc.sample_count();
  JointVector previous = initial_q_;
  ControllerWorkspace ws;
  for (int k = 0; k <= samples; ++k) {
    const double t = k * tc.sample_period_s;
    const DesiredMotion desired = trajectory_.at(t);
    const auto where = [&] {
      return fmt::format("t = {:.3f} s, position ({:.4f}, {:.4f}, {:.4f}) m", t,
                         desired.position_m.x(), desired.position_m.y(), desired.position_m.z());
    };
    JointVector q;
    try {
      q = inverse_kinematics(plant_, pose_of(desired), config_.initial_configuration);
    } catch (const InputError& e) {
      throw InputError("trajectory", "a path inside the workspace",
                       fmt::format("{} unreachable ({})", where(), e.what()));
    }
    compute_joint_trig(plant_, q, ws.dynamics.trig);
    forward_kinematics(plant_, ws.dynamics.trig, ws.dynamics.frames);
    geometric_jacobian(ws.dynamics.frames, ws.jacobian);
    ws.lu.compute(ws.jacobian);
    if (!(ws.lu.rcond() * config_.max_condition_number >= 1.0)) {
      throw InputError("trajectory", "a path clear of singularities",
                       fmt::format("{}: Jacobian condition number about {:.3g} (bound {:.3g})",
                                   where(), 1.0 / ws.lu.rcond(), config_.max_condition_number));
    }
    double jump = 0;
    for (int j = 0; j < 6; ++j) {
      jump = std::max(jump, std::abs(std::remainder(q[j] - previous[j], 2 * std::numbers::pi)));
    }
    if (jump > 0.5) {
      throw InputError("trajectory", "a path that keeps one arm configuration",
                       fmt::format("{}: the solution jumps by {:.3f} rad (a singularity is "
                                   "crossed)",
                                   where(), jump));
    }
    previous = q;
  }
}

namespace {

/// Hands the scalar kernel's samples to a TraceSink as TraceSample values.
struct TraceToSink {
  static constexpr bool kEnabled = true;
  TraceSink& sink;
  [[nodiscard]] std::size_t stride() const { return sink.record_every_steps(); }
  void record(const detail::scalar_kernels::TracePoint<double>& p) {
    const TraceSample sample{p.t_s,
                             {p.desired[0], p.desired[1], p.desired[2]},
                             {p.actual.x, p.actual.y, p.actual.z},
                             JointVector::Map(p.q),
                             JointVector::Map(p.qd),
                             JointVector::Map(p.tau_applied),
                             JointVector::Map(p.q_measured),
                             JointVector::Map(p.qd_estimated),
                             JointVector::Map(p.tau_commanded)};
    sink.record(sample);
  }
};

using ScalarScratch = detail::scalar_kernels::RunScratch<double>;
static_assert(std::is_trivially_default_constructible_v<ScalarScratch> &&
                  std::is_trivially_copyable_v<ScalarScratch> &&
                  std::is_trivially_destructible_v<ScalarScratch>,
              "SimulationWorkspace holds the scratch as bytes");
static_assert(sizeof(ScalarScratch) <= SimulationWorkspace::kScratchBytes &&
                  alignof(ScalarScratch) <= SimulationWorkspace::kScratchAlignment,
              "SimulationWorkspace::kScratchBytes is too small for the kernels' scratch");

ScalarScratch& scratch_of(SimulationWorkspace& ws) noexcept {
  return *std::launder(reinterpret_cast<ScalarScratch*>(ws.scratch));
}

}  // namespace

SimulationWorkspace::SimulationWorkspace() noexcept {
  ::new (static_cast<void*>(scratch)) ScalarScratch;
}

namespace {

SimulationOutcome to_outcome(const detail::LaneOutcome& lane, const SimulationConfig& config,
                             std::size_t servo_steps,
                             const std::array<double, 6>& torque_reference_nm) {
  SimulationOutcome out;
  for (std::size_t j = 0; j < 6; ++j) {
    out.peak_torque_nm[j] = lane.peak_torque_nm[j];
    out.peak_torque_ratio[j] = lane.peak_torque_nm[j] / torque_reference_nm[j];
    out.saturated_fraction[j] =
        lane.steps > 0 ? lane.saturated_steps[j] / static_cast<double>(lane.steps) : 0.0;
  }
  out.max_error_m = lane.max_error_m;
  out.steps = lane.steps;
  out.samples = lane.samples;
  out.max_joint_limit_excursion_rad = lane.max_excursion_rad;
  if (out.samples > 0) out.rms_error_m = std::sqrt(lane.square_sum / out.samples);
  if (lane.reason != DivergenceReason::None) {
    out.diverged = true;
    out.reason = lane.reason;
    out.stop_time_s = lane.stop_time_s;
    out.ev = config.penalty;
  } else {
    out.ev = std::sqrt(lane.error_sum);
    out.stop_time_s = static_cast<double>(servo_steps) * config.servo_period_s;
  }
  return out;
}

void put_gains(const Gains& gains, double* values) {
  for (int i = 0; i < 6; ++i) {
    values[i] = gains.kv[i];
    values[6 + i] = gains.kp[i];
  }
}

struct KernelEntry {
  LaneKernel kernel;
  detail::LaneRunFunction function;
  const char* cpu_feature;  ///< for __builtin_cpu_supports; nullptr: baseline x86-64
};

// Widest instruction set first, its register width first: the automatic choice is the first
// entry the CPU runs. Two registers a lane (avx2 x8, sse2 x4) measured 3 and 1.6 times slower
// than one (bench/README.md), so they are only there to be asked for.
constexpr KernelEntry kKernels[] = {
    {{SimdTarget::Avx512, 8}, &detail::run_lanes_avx512_8, "avx512f"},
    {{SimdTarget::Avx2, 4}, &detail::run_lanes_avx2_4, "avx2"},
    {{SimdTarget::Avx2, 8}, &detail::run_lanes_avx2_8, "avx2"},
    {{SimdTarget::Sse2, 2}, &detail::run_lanes_sse2_2, nullptr},
    {{SimdTarget::Sse2, 4}, &detail::run_lanes_sse2_4, nullptr},
};

bool cpu_has(const char* feature) {
  if (feature == nullptr) return true;
  __builtin_cpu_init();
  if (std::string_view(feature) == "avx512f") return __builtin_cpu_supports("avx512f");
  if (std::string_view(feature) == "avx2") return __builtin_cpu_supports("avx2");
  return false;
}

const KernelEntry* find_kernel(LaneKernel kernel) {
  for (const KernelEntry& entry : kKernels) {
    if (entry.kernel == kernel && cpu_has(entry.cpu_feature)) return &entry;
  }
  return nullptr;
}

}  // namespace

const char* to_string(SimdTarget target) noexcept {
  switch (target) {
    case SimdTarget::Scalar:
      return "scalar";
    case SimdTarget::Sse2:
      return "sse2";
    case SimdTarget::Avx2:
      return "avx2";
    case SimdTarget::Avx512:
      return "avx512";
  }
  return "unknown";
}

std::vector<LaneKernel> available_lane_kernels() {
  std::vector<LaneKernel> kernels{LaneKernel{}};
  for (const KernelEntry& entry : kKernels) {
    if (cpu_has(entry.cpu_feature)) kernels.push_back(entry.kernel);
  }
  return kernels;
}

LaneKernel lane_kernel_for(int lanes, std::string_view field) {
  if (lanes == 1) return LaneKernel{};
  if (lanes != 0 && lanes != 2 && lanes != 4 && lanes != 8) {
    throw InputError(field, "0 (automatic), 1 (scalar), 2, 4 or 8", std::to_string(lanes));
  }
  for (const KernelEntry& entry : kKernels) {
    // Automatic: the first entry this CPU runs (the widest instruction set, 8 lanes there).
    if ((lanes == 0 || entry.kernel.width == lanes) && cpu_has(entry.cpu_feature)) {
      return entry.kernel;
    }
  }
  std::vector<int> widths;  // what this CPU's instruction sets give, the scalar 1 included
  for (const LaneKernel& k : available_lane_kernels()) {
    if (std::find(widths.begin(), widths.end(), k.width) == widths.end()) widths.push_back(k.width);
  }
  std::sort(widths.begin(), widths.end());
  std::string list = "0 (automatic)";
  for (const int w : widths) list += fmt::format(", {}", w);
  throw InputError(field, fmt::format("a width this CPU runs: {}", list), std::to_string(lanes));
}

DesiredMotion Simulator::desired_at_step(std::size_t step) const noexcept {
  if (step >= kernels_->desired.size()) {
    return trajectory_.at(static_cast<double>(step) * config_.servo_period_s);
  }
  const detail::DesiredPoint& p = kernels_->desired[step];
  DesiredMotion m;
  for (int i = 0; i < 3; ++i) {
    m.position_m[i] = p.position[i];
    m.velocity_mps[i] = p.velocity[i];
    m.acceleration_mps2[i] = p.acceleration[i];
  }
  m.orientation = trajectory_.config().orientation;
  return m;
}

std::array<double, 6> Simulator::measurement_noise_rad(std::size_t step) const {
  std::array<double, 6> noise{};
  if (config_.servo.has_noise()) sensor_noise(config_.servo, step, noise.data());
  return noise;
}

SimulationOutcome Simulator::run(const Gains& gains, SimulationWorkspace& ws,
                                 TraceSink* trace) const {
  double values[detail::kGainValues];
  put_gains(gains, values);
  detail::LaneOutcome lane;
  if (trace != nullptr) {
    detail::scalar_kernels::run(kernels_->inputs, values, scratch_of(ws), &lane,
                                TraceToSink{*trace});
  } else {
    detail::scalar_kernels::run(kernels_->inputs, values, scratch_of(ws), &lane);
  }
  return to_outcome(lane, config_, servo_steps_, torque_reference_nm_);
}

void Simulator::run_batch(std::span<const Gains> gains, std::span<SimulationOutcome> out,
                          LaneKernel kernel) const {
  assert(out.size() == gains.size());
  const KernelEntry* entry = kernel.width > 1 ? find_kernel(kernel) : nullptr;
  if (entry == nullptr) {
    assert(kernel.width == 1);
    SimulationWorkspace ws;
    for (std::size_t i = 0; i < gains.size(); ++i) out[i] = run(gains[i], ws);
    return;
  }
  constexpr std::size_t kMaxWidth = 8;
  const auto width = static_cast<std::size_t>(kernel.width);
  double values[kMaxWidth * detail::kGainValues];
  detail::LaneOutcome lanes[kMaxWidth];
  for (std::size_t first = 0; first < gains.size(); first += width) {
    const std::size_t count = std::min(width, gains.size() - first);
    for (std::size_t k = 0; k < width; ++k) {
      // Padding: copies of the chunk's last set, whose results are dropped.
      put_gains(gains[first + std::min(k, count - 1)], values + k * detail::kGainValues);
    }
    entry->function(kernels_->inputs, values, lanes);
    for (std::size_t k = 0; k < count; ++k) {
      out[first + k] = to_outcome(lanes[k], config_, servo_steps_, torque_reference_nm_);
    }
  }
}

}  // namespace vssga::sim
