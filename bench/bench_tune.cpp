// One GA generation of 100 individuals on the real problem (case 1, default settings: 5 s
// trajectory, 1 ms RK4 servo loop), with the batch evaluator on 1 and 2 threads, scalar and in
// SIMD lanes (GainTuningProblem's lanes setting). Every
// iteration steps the same generation from the same state, so it does the same work.
// BM_ScenarioGeneration: the same generation over S scenarios (issue 24: cases 1-4 x payload
// 0 and 2 kg, the first S of them), items/s = simulations/s (evaluations x S), so that S = 8
// against S = 1 is the cost of a simulation inside a run over scenarios against a plain one.
// BM_ScenarioBatch: issue 24's target as worded, 100 fixed gain sets over the robust study's
// eight scenarios in one problem against the sum of the eight alone (bench/README.md).
// BM_SerialCallers: optimiser runs that ask for one gain set at a time (pagmo's de, sade, sga,
// cmaes, xnes), each on its own thread, evaluating alone or meeting at a
// core::EvaluationRendezvous (`vssga sweep --lockstep`), in evaluations/s of all runs together.
// Run: build/default/bench/bench_tune --benchmark_repetitions=3
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <thread>
#include <vector>

#include "vssga/app/tune/case_simulator.hpp"
#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/app/tune/scenario_problem.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"
#include "vssga/ga/genetic_algorithm.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

using namespace vssga;

/// Issue 24's eight scenarios: cases 1-4 with 0 kg, then with 2 kg of `payload_key`
/// ("payload_kg": a load the model assumes; "plant_payload_kg": one the plant carries, as the
/// robust study has it).
std::vector<app::Scenario> cases_and_payloads(const char* payload_key) {
  std::vector<app::Scenario> list;
  for (std::size_t k = 0; k < 8; ++k) {
    app::Scenario s;
    s.settings.insert("case", static_cast<std::int64_t>(k % 4 + 1));
    s.settings.insert(payload_key, k < 4 ? 0.0 : 2.0);
    list.push_back(std::move(s));
  }
  return list;
}

/// Steps generation 1 from the same initial state in every iteration; items: evaluations times
/// `simulations_per_evaluation` (the scenarios), per second.
void step_generation(benchmark::State& st, const ga::GeneticAlgorithm& algorithm,
                     std::size_t simulations_per_evaluation) {
  const ga::GaState initial = algorithm.initialize();
  std::size_t simulations = 0;
  for (auto _ : st) {
    st.PauseTiming();
    ga::GaState state = initial;
    st.ResumeTiming();
    algorithm.step(state);
    simulations += state.history.back().evaluations * simulations_per_evaluation;
    benchmark::DoNotOptimize(state.best.result.cost);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(simulations));
}

void BM_TuneGeneration(benchmark::State& st) {
  const app::TuneConfig config;  // the method's defaults
  auto simulator = std::make_shared<const sim::Simulator>(sim::puma560(), sim::puma560(),
                                                          app::make_trajectory_config(config, 1),
                                                          app::make_simulation_config(config));
  const app::GainTuningProblem problem(simulator, static_cast<int>(st.range(1)));
  core::BatchEvaluator evaluator(problem, static_cast<std::size_t>(st.range(0)));
  const ga::GeneticAlgorithm algorithm(app::make_ga_config(config), problem, evaluator);
  step_generation(st, algorithm, 1);
}
// Arguments: threads, lanes (1 = the scalar path, 0 = automatic SIMD lanes).
BENCHMARK(BM_TuneGeneration)
    ->ArgNames({"threads", "lanes"})
    ->ArgsProduct({{1, 2}, {1, 0}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(5.0);

void BM_ScenarioGeneration(benchmark::State& st) {
  app::TuneConfig config;  // the method's defaults
  const auto count = static_cast<std::size_t>(st.range(2));
  config.scenarios = cases_and_payloads("payload_kg");
  config.scenarios.resize(count);
  const app::ScenarioProblem problem(
      app::make_scenario_simulators(config, config.scenarios, app::tuning_robot(config)),
      app::make_scenario_objective(config, config.scenarios), static_cast<int>(st.range(1)));
  core::BatchEvaluator evaluator(problem, static_cast<std::size_t>(st.range(0)));
  const ga::GeneticAlgorithm algorithm(app::make_ga_config(config), problem, evaluator);
  step_generation(st, algorithm, count);
}
// Arguments: threads, lanes (0 = automatic SIMD lanes), scenarios.
BENCHMARK(BM_ScenarioGeneration)
    ->ArgNames({"threads", "lanes", "scenarios"})
    ->ArgsProduct({{2}, {0}, {1, 8}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(5.0);

/// `count` fixed gain sets spread over Table 1's box (Kv [50, 220], Kp [1000, 35000]) by an
/// additive golden-ratio sequence: the same points for every argument, no RNG, no GA.
std::vector<double> fixed_gain_sets(std::size_t count) {
  std::vector<double> points(count * app::kGainCount);
  double u = 0.5;
  for (std::size_t i = 0; i < points.size(); ++i) {
    u += 0.6180339887498949;
    u -= static_cast<double>(static_cast<long>(u));
    const bool is_kv = i % app::kGainCount < app::kGainCount / 2;
    points[i] = is_kv ? 50.0 + 170.0 * u : 1000.0 + 34000.0 * u;
  }
  return points;
}

/// One batch of 100 gain sets through the batch evaluator on 2 threads over scenario
/// `range(0)` of the robust study's eight alone (0-7), or over all eight in one ScenarioProblem
/// (8), under the ideal plant (`range(1)` 0) or the puma servo loop (1). Issue 24's
/// target compares the whole-set time with the sum of the eight single-scenario times
/// (bench/README.md): the points are fixed, so every argument simulates the same gain sets and
/// the difference is the cost of running the scenarios inside one problem.
void BM_ScenarioBatch(benchmark::State& st) {
  app::TuneConfig config;  // the method's defaults
  if (st.range(1) == 1) config.simulation.servo.plant = sim::ServoPlant::Puma;
  std::vector<app::Scenario> list = cases_and_payloads("plant_payload_kg");
  const auto which = static_cast<std::size_t>(st.range(0));
  if (which < list.size()) list = {list[which]};
  const app::ScenarioProblem problem(
      app::make_scenario_simulators(config, list, app::tuning_robot(config)),
      app::make_scenario_objective(config, list), 0);
  core::BatchEvaluator evaluator(problem, 2);
  constexpr std::size_t kGainSets = 100;
  const std::vector<double> points = fixed_gain_sets(kGainSets);
  std::vector<core::EvaluationResult> out(kGainSets);
  for (auto _ : st) {
    evaluator.evaluate(points, out);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * kGainSets * list.size()));
}
// Arguments: scenario (0-7 alone, 8 = all eight), plant (0 ideal, 1 puma); automatic SIMD lanes.
BENCHMARK(BM_ScenarioBatch)
    ->ArgNames({"scenario", "plant"})
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7, 8}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

/// `range(1)` runs on their own threads, each asking for 24 gain sets of Table 1's box (all
/// stable: whole simulations, where the runs of a study spend their time) one at a time, case 1
/// of the method's defaults, automatic lanes. `range(0)` 0: each run
/// evaluates its own points (the path without --lockstep: two runs keep two cores busy);
/// 1: the runs meet at a rendezvous, seated from the start, a batch led on 2 threads.
void BM_SerialCallers(benchmark::State& st) {
  const app::TuneConfig config;  // the method's defaults
  auto simulator = std::make_shared<const sim::Simulator>(sim::puma560(), sim::puma560(),
                                                          app::make_trajectory_config(config, 1),
                                                          app::make_simulation_config(config));
  const app::GainTuningProblem problem(simulator, 0);
  const bool lockstep = st.range(0) == 1;
  const auto runs = static_cast<std::size_t>(st.range(1));
  constexpr std::size_t kPointsPerRun = 24;
  const std::vector<double> points = fixed_gain_sets(runs * kPointsPerRun);
  core::EvaluationRendezvous rendezvous;
  std::vector<std::unique_ptr<core::ContainedProblem>> contained;
  std::vector<std::unique_ptr<core::RendezvousProblem>> seats;
  for (std::size_t r = 0; r < runs; ++r) {
    contained.push_back(std::make_unique<core::ContainedProblem>(problem, 1e3));
    if (lockstep) {
      seats.push_back(
          std::make_unique<core::RendezvousProblem>(rendezvous, "case1", *contained[r], 2));
    }
  }
  for (auto _ : st) {
    std::vector<std::jthread> threads;
    for (std::size_t r = 0; r < runs; ++r) {
      if (lockstep) seats[r]->join();
      threads.emplace_back([&, r] {
        const core::EvaluationProblem& own =
            lockstep ? static_cast<const core::EvaluationProblem&>(*seats[r]) : *contained[r];
        auto ws = own.make_workspace();
        double sum = 0;
        for (std::size_t k = 0; k < kPointsPerRun; ++k) {
          const std::size_t i = r * kPointsPerRun + k;
          sum += own.evaluate(std::span(points).subspan(i * app::kGainCount, app::kGainCount), *ws)
                     .cost;
        }
        benchmark::DoNotOptimize(sum);
        if (lockstep) seats[r]->leave();
      });
    }
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * runs * kPointsPerRun));
}
// Arguments: lockstep (0 alone, 1 at a rendezvous), runs in flight.
BENCHMARK(BM_SerialCallers)
    ->ArgNames({"lockstep", "runs"})
    ->Args({0, 2})
    ->Args({1, 8})
    ->Args({1, 16})
    ->Args({1, 32})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(5.0);

}  // namespace

BENCHMARK_MAIN();
