// The cost of the checkpoint that `vssga tune` writes after every generation, at the size a
// default run reaches by its end (issue 4's whole-run target): population 100 with 144-bit
// genomes, `cache_entries` evaluated points, one history record per generation.
// BM_CheckpointWrite: serialise, write to a temporary name, fsync, rename (the real path).
// BM_CheckpointRead: read and verify the same file (what a resume pays once).
// Run: build/default/bench/bench_checkpoint --benchmark_min_time=1
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/core/rng_streams.hpp"

namespace {

using namespace vssga;
namespace fs = std::filesystem;

constexpr int kPopulation = 100;
constexpr std::size_t kGenes = 12;

/// A state of the shape a default run has after `generations` generations with
/// `cache_entries` distinct evaluated points; the values are random, which is what matters
/// for the size of the text.
ga::GaState synthetic_state(std::size_t cache_entries, int generations) {
  core::RngStreams streams(7);
  auto rng = streams.stream(0, 0, 0);
  const auto uniform = [&rng] { return rng.uniform01(); };
  std::vector<ga::Interval> intervals;
  std::vector<int> bits;
  for (std::size_t i = 0; i < kGenes; ++i) {
    intervals.push_back({0.0, i < 6 ? 340.0 : 68000.0});
    bits.push_back(i < 6 ? 8 : 16);
  }
  const ga::SearchSpace space(intervals, bits);
  const auto point = [&] {
    std::vector<double> x(kGenes);
    for (std::size_t i = 0; i < kGenes; ++i) x[i] = intervals[i].hi * uniform();
    return x;
  };

  ga::GaState s;
  s.next_generation = generations + 1;
  s.space = space;
  for (int k = 0; k < kPopulation; ++k) {
    std::string genome(144, '0');
    for (char& c : genome) c = uniform() < 0.5 ? '0' : '1';
    s.population.push_back({ga::Genome::from_string(genome), point(), {uniform(), false}});
  }
  s.best = {point(), {uniform(), false}, generations / 2};
  while (s.cache.size() < cache_entries)
    s.cache.emplace(ga::cache_key(point()), core::EvaluationResult{uniform(), false});
  for (int g = 0; g <= generations; ++g) {
    ga::GenerationRecord r;
    r.generation = g;
    r.best_cost = uniform();
    r.best_x = point();
    r.pop_best = r.pop_mean = r.pop_median = r.pop_worst = uniform();
    r.space = space;
    r.evaluations = 94;
    r.wall_time_s = uniform();
    s.history.push_back(std::move(r));
  }
  s.evaluations = cache_entries;
  return s;
}

fs::path scratch_file() {
  return fs::temp_directory_path() /
         ("vssga-bench-checkpoint-" + std::to_string(::getpid()) + ".vck");
}

void BM_CheckpointWrite(benchmark::State& st) {
  const ga::GaState state = synthetic_state(static_cast<std::size_t>(st.range(0)), 200);
  const fs::path path = scratch_file();
  for (auto _ : st) app::write_checkpoint(path, state, {"0123456789abcdef", 1});
  st.counters["bytes"] = static_cast<double>(fs::file_size(path));
  fs::remove(path);
}
BENCHMARK(BM_CheckpointWrite)
    ->ArgName("cache_entries")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(20000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_CheckpointRead(benchmark::State& st) {
  const ga::GaState state = synthetic_state(static_cast<std::size_t>(st.range(0)), 200);
  const fs::path path = scratch_file();
  app::write_checkpoint(path, state, {"0123456789abcdef", 1});
  for (auto _ : st) benchmark::DoNotOptimize(app::read_checkpoint(path, {"0123456789abcdef", 1}));
  fs::remove(path);
}
BENCHMARK(BM_CheckpointRead)
    ->ArgName("cache_entries")
    ->Arg(20000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
