// Cost of the closed loop: one whole 5 s evaluation (5000 servo steps at 1 ms) on one thread,
// with RK4 and with semi-implicit Euler; a servo step is the evaluation time / 5000. The
// "_puma" variants run the realistic servo loop of simulation.plant = "puma" (encoder counts,
// difference velocity, one period of delay, torque limits; docs/METHOD.md section 4.1) beside
// the ideal one, for the ratio of issue 22.
// Run: build/default/bench/bench_simulation --benchmark_repetitions=3
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "vssga/sim/puma560.hpp"
#include "vssga/sim/simulator.hpp"

namespace {

using namespace vssga;

void BM_Evaluation(benchmark::State& st, sim::Integrator integrator, bool puma_loop) {
  sim::SimulationConfig config;
  config.integrator = integrator;
  if (puma_loop) config.servo = sim::puma560_servo_loop();
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), sim::case_trajectory(1), config);
  sim::SimulationWorkspace ws;
  sim::Gains gains;
  for (auto _ : st) {
    const sim::SimulationOutcome outcome = simulator.run(gains, ws);
    benchmark::DoNotOptimize(outcome.ev);
  }
  // Seconds per servo step (controller + plant integration over one period).
  st.counters["s_per_servo_step"] = benchmark::Counter(
      static_cast<double>(simulator.servo_steps()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_CAPTURE(BM_Evaluation, rk4, sim::Integrator::Rk4, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Evaluation, rk4_puma, sim::Integrator::Rk4, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Evaluation, semi_implicit_euler, sim::Integrator::SemiImplicitEuler, false)
    ->Unit(benchmark::kMillisecond);

void BM_ServoStepController(benchmark::State& st) {
  const sim::ResolvedAccelerationController controller(sim::puma560(), 1e8);
  const sim::CaseTrajectory trajectory(sim::case_trajectory(1));
  sim::ControllerWorkspace ws;
  sim::JointVector q;
  q << 0.0002, 1.2424, 2.2777, 0.0002, 1.1922, -0.0001;
  const sim::JointVector qd = sim::JointVector::Constant(0.1);
  const sim::Gains gains;
  double t = 0;
  for (auto _ : st) {
    const sim::ControlOutput out = controller.control(q, qd, trajectory.at(t), gains, ws);
    benchmark::DoNotOptimize(out.tau);
    t = t < 5 ? t + 1e-3 : 0;
  }
}
BENCHMARK(BM_ServoStepController);

/// Evaluations per second on one core: 64 gain sets of the search space (none diverges), case
/// 1, defaults, through Simulator::run_batch with one lane kernel. The scalar kernel
/// (scalar_x1) is the baseline of the same run; items/s = evaluations/s. BM_BatchPuma: the
/// same under the puma servo loop.
void BM_Batch(benchmark::State& st, sim::LaneKernel kernel, bool puma_loop) {
  sim::SimulationConfig config;
  if (puma_loop) config.servo = sim::puma560_servo_loop();
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), sim::case_trajectory(1), config);
  std::vector<sim::Gains> sets(64);
  std::uint64_t seed = 99;
  const auto next01 = [&seed] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  for (sim::Gains& g : sets) {
    for (int k = 0; k < 6; ++k) {
      g.kv[k] = 150 + 50 * next01();
      g.kp[k] = 8000 + 4000 * next01();
    }
  }
  std::vector<sim::SimulationOutcome> out(sets.size());
  for (auto _ : st) {
    simulator.run_batch(sets, out, kernel);
    benchmark::DoNotOptimize(out.data());
  }
  for (const auto& o : out) {
    if (o.diverged) st.SkipWithError("a benchmark gain set diverged");
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(sets.size()));
}

const bool kBatchRegistered = [] {
  for (const bool puma_loop : {false, true}) {
    for (const sim::LaneKernel kernel : sim::available_lane_kernels()) {
      const std::string name = std::string(puma_loop ? "BM_BatchPuma/" : "BM_Batch/") +
                               sim::to_string(kernel.target) + "_x" + std::to_string(kernel.width);
      benchmark::RegisterBenchmark(name.c_str(), BM_Batch, kernel, puma_loop)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
