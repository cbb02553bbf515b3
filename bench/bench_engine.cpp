/// Costs of the optimisation engine, apart from the simulation it drives.
///
/// BM_GenerationStep: one GA generation (ranking, 47 pairs of selection/crossover/mutation on
/// 144-bit genomes, decoding, cache look-ups, statistics) of 100 individuals on a trivial
/// problem, i.e. the engine's own overhead per generation.
/// BM_BatchEvaluator/threads:N: a batch of CPU-bound items (~10 ms each, a fixed dependent
/// loop) on N threads; threads:1 is the serial baseline for the speed-up.
/// Build Release (the default preset) and run e.g. `bench_engine --benchmark_min_time=1`.

#include <benchmark/benchmark.h>

#include <memory>
#include <span>
#include <vector>

#include "vssga/core/batch_evaluator.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

namespace {

using vssga::core::BatchEvaluator;
using vssga::core::EvaluationProblem;
using vssga::core::EvaluationResult;
using vssga::core::EvaluationWorkspace;

class NoWorkspaceProblem : public EvaluationProblem {
 public:
  [[nodiscard]] std::size_t dimension() const override { return 12; }
  [[nodiscard]] std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<EvaluationWorkspace>();
  }
};

/// Sum of squares around a fixed point: nanoseconds, so the GA's own work dominates.
class TrivialProblem final : public NoWorkspaceProblem {
 public:
  [[nodiscard]] EvaluationResult evaluate(std::span<const double> x,
                                          EvaluationWorkspace&) const override {
    double cost = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double d = (x[i] - (i < 6 ? 120.0 : 20000.0)) / (i < 6 ? 170.0 : 34000.0);
      cost += d * d;
    }
    return {cost, false};
  }
};

/// A fixed chain of dependent floating-point operations, about 10 ms on a current x86 core:
/// stands in for one simulation without memory traffic, so the threads scale on compute only.
class BusyProblem final : public NoWorkspaceProblem {
 public:
  static constexpr long kIterations = 6'000'000;

  [[nodiscard]] EvaluationResult evaluate(std::span<const double> x,
                                          EvaluationWorkspace&) const override {
    double acc = x[0];
    for (long k = 0; k < kIterations; ++k) {
      acc = acc * 0.999999 + x[static_cast<std::size_t>(k) % 12] * 1e-6;
    }
    return {acc, false};
  }
};

vssga::ga::GaConfig gains_config() {
  using vssga::ga::Interval;
  std::vector<Interval> intervals(6, Interval{50.0, 220.0});
  intervals.insert(intervals.end(), 6, Interval{1000.0, 35000.0});
  std::vector<int> bits(6, 8);
  bits.insert(bits.end(), 6, 16);

  vssga::ga::GaConfig config;  // Table 1 defaults: population 100, 6 elites, ...
  config.generations = vssga::ga::GaConfig::kMaxGenerations;  // never finished in the loop
  config.space = vssga::ga::SearchSpace(std::move(intervals), std::move(bits));
  config.initial_center = {200, 200, 200, 200, 200, 200, 10000, 10000, 10000, 10000, 10000, 10000};
  config.initial_half_widths = {20, 20, 20, 20, 20, 20, 5000, 5000, 5000, 5000, 5000, 5000};
  config.stagnation.half_widths = {50,    50,    50,    50,    50,    50,
                                   10000, 10000, 10000, 10000, 10000, 10000};
  return config;
}

void BM_GenerationStep(benchmark::State& st) {
  const TrivialProblem problem;
  BatchEvaluator evaluator(problem, 1);
  const vssga::ga::GeneticAlgorithm ga(gains_config(), problem, evaluator);
  const vssga::ga::GaState initial = ga.initialize();
  vssga::ga::GaState state;
  for (auto _ : st) {
    // Restart from generation 0 each time (outside the timing), so the cache and history do
    // not grow across iterations and every iteration measures the same generation.
    st.PauseTiming();
    state = initial;
    st.ResumeTiming();
    ga.step(state);
    benchmark::DoNotOptimize(state.population.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(ga.config().population));
  st.SetLabel("items = individuals");
}
BENCHMARK(BM_GenerationStep)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_BatchEvaluator(benchmark::State& st) {
  constexpr std::size_t kItems = 8;
  const BusyProblem problem;
  BatchEvaluator evaluator(problem, static_cast<std::size_t>(st.range(0)));
  std::vector<double> points(kItems * problem.dimension());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = 1.0 + 0.01 * static_cast<double>(i);
  std::vector<EvaluationResult> out(kItems);
  for (auto _ : st) {
    evaluator.evaluate(points, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(kItems));
  st.SetLabel("items = evaluations");
}
// Wall-clock time (UseRealTime): the work runs on TBB threads, not on the timing thread.
BENCHMARK(BM_BatchEvaluator)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->DisplayAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
