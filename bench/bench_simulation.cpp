// Cost of the closed loop: one whole 5 s evaluation (5000 servo steps at 1 ms) on one thread,
// with RK4 and with semi-implicit Euler; a servo step is the evaluation time / 5000.
// Run: build/default/bench/bench_simulation --benchmark_repetitions=3
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "vssga/sim/puma560.hpp"
#include "vssga/sim/simulator.hpp"

namespace {

using namespace vssga;

void BM_Evaluation(benchmark::State& st, sim::Integrator integrator) {
  sim::SimulationConfig config;
  config.integrator = integrator;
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
BENCHMARK_CAPTURE(BM_Evaluation, rk4, sim::Integrator::Rk4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Evaluation, semi_implicit_euler, sim::Integrator::SemiImplicitEuler)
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

}  // namespace

BENCHMARK_MAIN();
