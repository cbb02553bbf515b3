// Per-call cost of the kinematics and dynamics kernels, each including its trigonometry.
// Run: build/default/bench/bench_dynamics --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "bench_states.hpp"
#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/inverse_kinematics.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

using namespace vssga;

const auto& pool() {
  static const auto states = bench::make_state_pool(sim::puma560());
  return states;
}

void BM_ForwardKinematics(benchmark::State& st) {
  const sim::RobotModel& model = sim::puma560();
  sim::DynamicsWorkspace ws;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = pool()[i++ % bench::kStatePoolSize];
    sim::compute_joint_trig(model, s.q, ws.trig);
    sim::forward_kinematics(model, ws.trig, ws.frames);
    benchmark::DoNotOptimize(ws.frames.ee_position);
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_FkJacobianJdotQd(benchmark::State& st) {
  const sim::RobotModel& model = sim::puma560();
  sim::DynamicsWorkspace ws;
  sim::Matrix6 jacobian;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = pool()[i++ % bench::kStatePoolSize];
    sim::compute_joint_trig(model, s.q, ws.trig);
    sim::forward_kinematics(model, ws.trig, ws.frames);
    sim::geometric_jacobian(ws.frames, jacobian);
    sim::Vector6 jdot = sim::jacobian_dot_times_qd(ws.frames, s.qd);
    benchmark::DoNotOptimize(jacobian);
    benchmark::DoNotOptimize(jdot);
  }
}
BENCHMARK(BM_FkJacobianJdotQd);

void BM_InverseDynamicsRne(benchmark::State& st) {
  const sim::RobotModel& model = sim::puma560();
  sim::DynamicsWorkspace ws;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = pool()[i++ % bench::kStatePoolSize];
    sim::JointVector tau = sim::inverse_dynamics(model, s.q, s.qd, s.qdd, {}, ws);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_InverseDynamicsRne);

void BM_MassMatrix(benchmark::State& st) {
  const sim::RobotModel& model = sim::puma560();
  sim::DynamicsWorkspace ws;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = pool()[i++ % bench::kStatePoolSize];
    sim::Matrix6 mass = sim::mass_matrix(model, s.q, true, ws);
    benchmark::DoNotOptimize(mass);
  }
}
BENCHMARK(BM_MassMatrix);

void BM_ForwardDynamics(benchmark::State& st) {
  const sim::RobotModel& model = sim::puma560();
  sim::DynamicsWorkspace ws;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& s = pool()[i++ % bench::kStatePoolSize];
    sim::JointVector qdd = sim::forward_dynamics(model, s.q, s.qd, s.qdd, {}, ws);
    benchmark::DoNotOptimize(qdd);
  }
}
BENCHMARK(BM_ForwardDynamics);

void BM_InverseKinematics(benchmark::State& st) {
  const sim::RobotModel& model = sim::puma560();
  std::array<sim::Matrix4, bench::kStatePoolSize> poses;
  std::array<sim::ArmConfiguration, bench::kStatePoolSize> configurations;
  sim::DynamicsWorkspace ws;
  for (std::size_t k = 0; k < bench::kStatePoolSize; ++k) {
    sim::compute_joint_trig(model, pool()[k].q, ws.trig);
    sim::forward_kinematics(model, ws.trig, ws.frames);
    poses[k] = sim::end_effector_pose(ws.frames);
    configurations[k] = sim::configuration_of(model, pool()[k].q);
  }
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t k = i++ % bench::kStatePoolSize;
    sim::JointVector q = sim::inverse_kinematics(model, poses[k], configurations[k]);
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_InverseKinematics);

}  // namespace

BENCHMARK_MAIN();
