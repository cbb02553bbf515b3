#include "vssga/app/baselines/pagmo_baselines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sea.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/config.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>
#include <stdexcept>
#include <string>

#include "vssga/core/error.hpp"
#include "vssga/core/rng_streams.hpp"
#include "vssga/core/statistics.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

namespace vssga::app {
namespace {

using Clock = std::chrono::steady_clock;

/// Stream purpose of the pagmo seeds under the run's master seed (the GA keeps purposes
/// below 1000): (kPagmoSeed, 0, 0) seeds the algorithm, (kPagmoSeed, 0, 1) the population.
constexpr std::uint64_t kPagmoSeed = 1000;

unsigned pagmo_seed(std::uint64_t master_seed, std::uint64_t index) {
  core::Rng rng = core::RngStreams(master_seed).stream(kPagmoSeed, 0, index);
  return static_cast<unsigned>(rng.next_u64() >> 32);
}

/// Thrown before an evaluation that would exceed the budget; ends the run.
struct BudgetReached : std::runtime_error {
  BudgetReached() : std::runtime_error("evaluation budget reached") {}
};

/// What every copy pagmo makes of the problem shares: the problem, its evaluator, the serial
/// workspace, the evaluation count against the budget and the best-so-far.
struct Context {
  const core::EvaluationProblem* problem = nullptr;
  core::BatchEvaluator* evaluator = nullptr;
  std::unique_ptr<core::EvaluationWorkspace> workspace;
  pagmo::vector_double lower, upper;
  std::size_t evaluations = 0;
  std::size_t limit = std::numeric_limits<std::size_t>::max();
  std::size_t penalized = 0;
  int generation = 0;
  ga::BestSoFar best;
  bool has_best = false;
  std::vector<core::EvaluationResult> results;  // the batch path's output

  void reserve(std::size_t n) const {
    if (n > limit - std::min(limit, evaluations)) throw BudgetReached();
  }
  /// Counts one evaluation; the best-so-far changes only on a strictly lower cost, points
  /// taken in order (a batch in index order), as in the GA.
  void record(std::span<const double> x, const core::EvaluationResult& r) {
    ++evaluations;
    if (r.penalized) ++penalized;
    if (!has_best || r.cost < best.result.cost) {
      best = ga::BestSoFar{std::vector<double>(x.begin(), x.end()), r, generation};
      has_best = true;
    }
  }
};

/// The pagmo problem (a UDP): minimise Ev over the box of the original search space.
struct TuningUdp {
  std::shared_ptr<Context> context;

  [[nodiscard]] pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    Context& c = *context;
    c.reserve(1);
    const core::EvaluationResult r = c.problem->evaluate(x, *c.workspace);
    c.record(x, r);
    return {r.cost};
  }
  [[nodiscard]] std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {context->lower, context->upper};
  }
  [[nodiscard]] std::string get_name() const { return "vssga gain tuning (Ev)"; }
  /// One serial workspace: pagmo must not call fitness from several threads.
  [[nodiscard]] pagmo::thread_safety get_thread_safety() const {
    return pagmo::thread_safety::none;
  }
};

/// The pagmo batch evaluator (a UDBFE) over core::BatchEvaluator: a generation in parallel
/// and in SIMD lanes, results in input order, so identical to the serial path bit for bit.
struct TuningBfe {
  [[nodiscard]] pagmo::vector_double operator()(const pagmo::problem& p,
                                                const pagmo::vector_double& dvs) const {
    const TuningUdp* udp = p.extract<TuningUdp>();
    if (udp == nullptr) throw std::logic_error("TuningBfe: not a vssga tuning problem");
    Context& c = *udp->context;
    const std::size_t dim = c.problem->dimension();
    const std::size_t n = dvs.size() / dim;
    c.reserve(n);
    c.results.resize(n);
    c.evaluator->evaluate(dvs, c.results);
    pagmo::vector_double f(n);
    const std::span<const double> all(dvs);
    for (std::size_t i = 0; i < n; ++i) {
      c.record(all.subspan(i * dim, dim), c.results[i]);
      f[i] = c.results[i].cost;
    }
    return f;
  }
  [[nodiscard]] std::string get_name() const { return "vssga core::BatchEvaluator"; }
};

std::shared_ptr<Context> make_context(const core::EvaluationProblem& problem,
                                      core::BatchEvaluator& evaluator,
                                      std::span<const double> lower,
                                      std::span<const double> upper) {
  auto c = std::make_shared<Context>();
  c->problem = &problem;
  c->evaluator = &evaluator;
  c->workspace = problem.make_workspace();
  c->lower.assign(lower.begin(), lower.end());
  c->upper.assign(upper.begin(), upper.end());
  return c;
}

/// pagmo's defaults except: gen = 1 (the run calls evolve once per generation, for the
/// per-generation history, the stop request and the budget), memory = true where pagmo has
/// it (so successive calls continue one run instead of restarting the adaptation),
/// force_bounds = true for cmaes and xnes (the search space is a box; by default their
/// samples may leave it), gaco's ker = min(63, population) (pagmo needs ker <= population).
/// pso_gen and gaco evaluate through the batch evaluator.
pagmo::algorithm make_algorithm(const std::string& name, unsigned seed, unsigned population) {
  if (name == "sga")
    return pagmo::algorithm{
        pagmo::sga(1u, .90, 1., .02, 1., 2u, "exponential", "polynomial", "tournament", seed)};
  if (name == "de") return pagmo::algorithm{pagmo::de(1u, 0.8, 0.9, 2u, 1e-6, 1e-6, seed)};
  if (name == "sade") return pagmo::algorithm{pagmo::sade(1u, 2u, 1u, 1e-6, 1e-6, true, seed)};
  if (name == "de1220")
    return pagmo::algorithm{pagmo::de1220(1u, pagmo::de1220_statics<void>::allowed_variants, 1u,
                                          1e-6, 1e-6, true, seed)};
  if (name == "pso")
    return pagmo::algorithm{pagmo::pso(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed)};
  if (name == "pso_gen") {
    pagmo::pso_gen a(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed);
    a.set_bfe(pagmo::bfe{TuningBfe{}});
    return pagmo::algorithm{std::move(a)};
  }
  if (name == "cmaes")
    return pagmo::algorithm{pagmo::cmaes(1u, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, true, true, seed)};
  if (name == "xnes")
    return pagmo::algorithm{pagmo::xnes(1u, -1, -1, -1, -1, 1e-6, 1e-6, true, true, seed)};
  if (name == "gaco") {
    pagmo::gaco a(1u, std::min(63u, population), 1.0, 0., 0.01, 1u, 7u, 100000u, 100000u, 0., true,
                  seed);
    a.set_bfe(pagmo::bfe{TuningBfe{}});
    return pagmo::algorithm{std::move(a)};
  }
  if (name == "sea") return pagmo::algorithm{pagmo::sea(1u, seed)};
  throw std::logic_error(fmt::format("make_algorithm: no pagmo algorithm \"{}\"", name));
}

/// Evaluations one generation of `name` costs: one offspring for sea, a population for the
/// others (the run measures the real cost and keeps the larger).
std::size_t expected_generation_cost(const std::string& name, std::size_t population) {
  return name == "sea" ? 1 : population;
}

std::string one_line(std::string text) {
  std::string out;
  bool space = false;
  for (const char ch : text) {
    if (ch == '\n' || ch == '\t' || ch == ' ') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += ch;
  }
  return out;
}

}  // namespace

void register_pagmo_baselines() noexcept {
  set_baseline_runner(&run_pagmo_baseline);
}

BaselineRun run_pagmo_baseline(const TuneConfig& config, const core::EvaluationProblem& problem,
                               core::BatchEvaluator& evaluator,
                               const std::function<void(const ga::GenerationRecord&)>& observer,
                               const StopToken& stop) {
  const ga::GaConfig ga_config = make_ga_config(config);
  const std::size_t population = ga_config.population;
  const std::size_t budget = static_cast<std::size_t>(config.population) *
                             static_cast<std::size_t>(config.generations + 1);
  std::vector<double> lower, upper;
  for (const ga::Interval& i : ga_config.space.intervals()) {
    lower.push_back(i.lo);
    upper.push_back(i.hi);
  }

  BaselineRun run;
  // Generation 0: the VSS-GA's own initial population and its evaluation.
  const ga::GeneticAlgorithm initial(ga_config, problem, evaluator);
  run.state = initial.initialize(observer);
  ga::GaState& state = run.state;

  const auto context = make_context(problem, evaluator, lower, upper);
  context->evaluations = state.evaluations;
  context->penalized = state.penalized;
  context->limit = budget;
  context->best = state.best;
  context->has_best = true;

  const unsigned algorithm_seed = pagmo_seed(config.seed, 0);
  pagmo::population pop{pagmo::problem{TuningUdp{context}}, 0u, pagmo_seed(config.seed, 1)};
  for (const ga::Individual& individual : state.population)
    pop.push_back(individual.x, pagmo::vector_double{individual.result.cost});
  pagmo::algorithm algorithm =
      make_algorithm(config.algorithm, algorithm_seed, static_cast<unsigned>(population));

  std::size_t generation_cost = expected_generation_cost(config.algorithm, population);
  int generation = 1;
  while (context->evaluations + generation_cost <= budget) {
    if (stop.stop_requested()) {
      run.stopped = true;
      break;
    }
    const auto start = Clock::now();
    const std::size_t evaluations_before = context->evaluations;
    const std::size_t penalized_before = context->penalized;
    context->generation = generation;
    bool budget_reached = false;
    try {
      pop = algorithm.evolve(pop);
    } catch (const BudgetReached&) {
      budget_reached = true;  // the generation is cut short: recorded, then the run ends
    }
    const std::size_t used = context->evaluations - evaluations_before;
    if (used == 0 && !budget_reached) break;  // pagmo stopped evaluating: nothing more to gain
    generation_cost = std::max(generation_cost, used);
    const pagmo::vector_double costs = [&] {
      pagmo::vector_double f;
      for (const pagmo::vector_double& fi : pop.get_f()) f.push_back(fi[0]);
      return f;
    }();
    const core::Summary summary = core::summarize(costs);
    state.history.push_back(ga::GenerationRecord{
        .generation = generation,
        .best_cost = context->best.result.cost,
        .best_x = context->best.x,
        .pop_best = summary.min,
        .pop_mean = summary.mean,
        .pop_median = summary.median,
        .pop_worst = summary.max,
        .vss_state = ga::VssState::Normal,
        .space = ga_config.space,
        .evaluations = used,
        .cache_hits = 0,
        .penalized = context->penalized - penalized_before,
        .wall_time_s = std::chrono::duration<double>(Clock::now() - start).count()});
    if (observer) observer(state.history.back());
    ++generation;
    if (budget_reached) break;
  }
  state.next_generation = generation;
  state.best = context->best;
  state.evaluations = context->evaluations;
  state.penalized = context->penalized;
  state.cache.clear();  // the GA's cache of generation 0; pagmo has none

  run.info = {
      {"pagmo_version", PAGMO_VERSION},
      {"algorithm", algorithm.get_name()},
      {"parameters", one_line(algorithm.get_extra_info())},
      {"evolve", "one call per generation (gen = 1), memory = true where pagmo has it"},
      {"batch_evaluator", (config.algorithm == "pso_gen" || config.algorithm == "gaco")
                              ? "core::BatchEvaluator (pagmo::bfe)"
                              : "none: pagmo evaluates serially"},
      {"algorithm_seed", std::to_string(algorithm_seed)},
      {"budget_evaluations", std::to_string(budget)},
      {"evaluations", std::to_string(state.evaluations)},
      {"generations", std::to_string(generation - 1)},
  };
  return run;
}

std::vector<double> pagmo_fitness(const core::EvaluationProblem& problem,
                                  core::BatchEvaluator& evaluator, std::span<const double> lower,
                                  std::span<const double> upper, std::span<const double> points,
                                  bool batch) {
  const pagmo::problem prob{TuningUdp{make_context(problem, evaluator, lower, upper)}};
  if (batch) {
    const pagmo::bfe bfe{TuningBfe{}};
    return bfe(prob, pagmo::vector_double(points.begin(), points.end()));
  }
  pagmo::problem serial = prob;
  std::vector<double> out;
  const std::size_t dim = problem.dimension();
  for (std::size_t i = 0; i < points.size() / dim; ++i) {
    const auto x = points.subspan(i * dim, dim);
    out.push_back(serial.fitness(pagmo::vector_double(x.begin(), x.end()))[0]);
  }
  return out;
}

}  // namespace vssga::app
