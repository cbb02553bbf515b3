#include "vssga/app/baselines/pagmo_baselines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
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
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "vssga/app/io/fnv1a.hpp"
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
/// workspace, the evaluation count against the budget, the best-so-far, and the costs pagmo
/// was given after generation 0, which with the seeds are all a resume needs (see PagmoCase).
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
  /// Every cost handed to pagmo after generation 0, in the order it asked for them.
  std::vector<double> costs;
  /// FNV-1a of the bit patterns of every point pagmo asked for after generation 0.
  std::uint64_t points_hash = kFnv1a64Start;
  /// While a resume replays the saved run: costs[0, replay_end) are handed back from `costs`
  /// instead of simulated, and `replayed` of them have been.
  bool replaying = false;
  std::size_t replay_end = 0, replayed = 0;

  void reserve(std::size_t n) const {
    if (n > limit - std::min(limit, evaluations)) throw BudgetReached();
  }
  void hash_point(std::span<const double> x) {
    for (const double v : x) {
      std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
      char bytes[8];
      for (char& b : bytes) {  // little-endian, whatever the machine
        b = static_cast<char>(bits & 0xff);
        bits >>= 8;
      }
      points_hash = fnv1a_64(std::string_view(bytes, sizeof bytes), points_hash);
    }
  }
  /// The next `n` saved costs, for a replay; pagmo asking for more than the run it replays
  /// did means it does not retrace that run.
  std::span<const double> replay(std::size_t n) {
    if (n > replay_end - replayed) {
      throw std::invalid_argument(fmt::format(
          "the replay of pagmo's run asked for more than the {} evaluations the checkpoint "
          "saved (another pagmo build, or edited costs)",
          replay_end));
    }
    evaluations += n;
    replayed += n;
    return std::span<const double>(costs).subspan(replayed - n, n);
  }
  /// Counts one evaluation; the best-so-far changes only on a strictly lower cost, points
  /// taken in order (a batch in index order), as in the GA.
  void record(std::span<const double> x, const core::EvaluationResult& r) {
    ++evaluations;
    if (r.penalized) ++penalized;
    costs.push_back(r.cost);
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
    c.hash_point(x);
    if (c.replaying) return {c.replay(1)[0]};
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
    const std::span<const double> all(dvs);
    for (std::size_t i = 0; i < n; ++i) c.hash_point(all.subspan(i * dim, dim));
    if (c.replaying) {
      const std::span<const double> saved = c.replay(n);
      return pagmo::vector_double(saved.begin(), saved.end());
    }
    c.results.resize(n);
    c.evaluator->evaluate(dvs, c.results);
    pagmo::vector_double f(n);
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

/// What a checkpoint holds of a case besides its GA state (BaselineCase::saved_state): a JSON
/// object, the costs as one string of 16-hex-digit bit patterns.
constexpr const char* kSavedFormat = "vssga-pagmo-replay-1";

std::string hex_of_costs(std::span<const double> costs) {
  std::string out;
  out.reserve(costs.size() * 16);
  for (const double c : costs) out += fmt::format("{:016x}", std::bit_cast<std::uint64_t>(c));
  return out;
}

std::vector<double> costs_of_hex(std::string_view text) {
  if (text.size() % 16 != 0) {
    throw std::invalid_argument(fmt::format(
        "\"baseline.costs\": expected 16 hex digits per cost, found {} characters", text.size()));
  }
  std::vector<double> out;
  out.reserve(text.size() / 16);
  for (std::size_t at = 0; at < text.size(); at += 16) {
    std::uint64_t bits = 0;
    const char* first = text.data() + at;
    const auto [end, error] = std::from_chars(first, first + 16, bits, 16);
    if (error != std::errc() || end != first + 16) {
      throw std::invalid_argument(fmt::format(
          "\"baseline.costs\": expected 16 hex digits, found \"{}\"", text.substr(at, 16)));
    }
    // Every cost handed to pagmo was finite (ContainedProblem); a NaN would break its sorting.
    const double cost = std::bit_cast<double>(bits);
    if (!std::isfinite(cost)) {
      throw std::invalid_argument(
          fmt::format("\"baseline.costs\": cost {} is {}, expected a finite cost", at / 16, cost));
    }
    out.push_back(cost);
  }
  return out;
}

/// The saved part of a checkpoint, parsed; every field checked for its type.
struct SavedRun {
  std::string algorithm, pagmo_version, points_hash;
  std::size_t evolve_calls = 0;
  std::vector<double> costs;
};

SavedRun parse_saved_run(std::string_view text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("\"baseline\": not JSON ({})", e.what()));
  }
  const auto field = [&j](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key))
      throw std::invalid_argument(fmt::format("\"baseline\": no field \"{}\"", key));
    return j[key];
  };
  const auto text_of = [&field](const char* key) {
    const nlohmann::json& v = field(key);
    if (!v.is_string())
      throw std::invalid_argument(
          fmt::format("\"baseline.{}\": expected a string, found {}", key, v.type_name()));
    return v.get<std::string>();
  };
  if (const std::string format = text_of("format"); format != kSavedFormat) {
    throw std::invalid_argument(
        fmt::format("\"baseline.format\": expected {}, found {}", kSavedFormat, format));
  }
  SavedRun saved;
  saved.algorithm = text_of("algorithm");
  saved.pagmo_version = text_of("pagmo_version");
  saved.points_hash = text_of("points_fnv1a");
  const nlohmann::json& calls = field("evolve_calls");
  if (!calls.is_number_unsigned())
    throw std::invalid_argument(
        fmt::format("\"baseline.evolve_calls\": expected a count, found {}", calls.type_name()));
  saved.evolve_calls = calls.get<std::size_t>();
  saved.costs = costs_of_hex(text_of("costs"));
  return saved;
}

/// One case of a pagmo algorithm (BaselineCase). Generation 0 is the VSS-GA's initial
/// population; then pagmo evolves it one generation per step() while a whole generation fits
/// the budget.
///
/// Resume by replay. pagmo's own serialisation (Boost) would save the algorithm, but in pagmo
/// 2.18 it leaves out state that the next generation reads: pso's and pso_gen's velocities and
/// memory flag, de1220's per-individual variants (a pso, pso_gen or de1220 saved and reloaded
/// continues differently from the uninterrupted one; docs/BASELINES.md). pagmo is
/// deterministic, though: from the same seeds, starting population and fitness values it
/// makes the same calls. So the checkpoint keeps every cost handed to pagmo after generation 0
/// and the number of evolve calls, and a resume rebuilds the algorithm and the population
/// (random engines and memory included) by making those calls again, the saved costs handed
/// back instead of simulated: the same state bit for bit, for every algorithm, through pagmo's
/// public interface, in the time of pagmo's bookkeeping alone. A hash of every point pagmo
/// asked for checks that the replay retraced the run, so a checkpoint that pagmo does not
/// retrace (another pagmo, edited costs) is refused, never continued from a wrong state.
class PagmoCase final : public BaselineCase {
 public:
  PagmoCase(const TuneConfig& config, const core::EvaluationProblem& problem,
            core::BatchEvaluator& evaluator, const CheckpointContents* resume,
            const Observer& observer)
      : algorithm_name_(config.algorithm),
        ga_config_(make_ga_config(config)),
        budget_(evaluation_budget(config)),
        algorithm_seed_(pagmo_seed(config.seed, 0)),
        generation_cost_(expected_generation_cost(config.algorithm, ga_config_.population)) {
    const ga::GeneticAlgorithm initial(ga_config_, problem, evaluator);
    if (resume == nullptr) {
      // Generation 0: the VSS-GA's own initial population and its evaluation.
      state_ = initial.initialize(observer);
      state_.cache.clear();  // the GA's cache of generation 0; pagmo has none
    } else {
      state_ = resume->state;
      initial.check_compatible(state_);  // std::invalid_argument naming what does not fit
    }
    std::vector<double> lower, upper;
    for (const ga::Interval& i : ga_config_.space.intervals()) {
      lower.push_back(i.lo);
      upper.push_back(i.hi);
    }
    context_ = make_context(problem, evaluator, lower, upper);
    context_->evaluations = state_.history.at(0).evaluations;
    context_->limit = budget_;
    pop_ = pagmo::population{pagmo::problem{TuningUdp{context_}}, 0u, pagmo_seed(config.seed, 1)};
    for (const ga::Individual& individual : state_.population)
      pop_.push_back(individual.x, pagmo::vector_double{individual.result.cost});
    algorithm_ = make_algorithm(config.algorithm, algorithm_seed_,
                                static_cast<unsigned>(ga_config_.population));
    if (resume != nullptr) replay(parse_saved_run(resume->baseline_state));
    context_->evaluations = state_.evaluations;
    context_->penalized = state_.penalized;
    context_->best = state_.best;
    context_->has_best = true;
    update_finished();
  }

  [[nodiscard]] const ga::GaState& state() const override { return state_; }

  [[nodiscard]] std::string saved_state() const override {
    const nlohmann::json j = {{"format", kSavedFormat},
                              {"algorithm", algorithm_name_},
                              {"pagmo_version", PAGMO_VERSION},
                              {"evolve_calls", evolve_calls_},
                              {"points_fnv1a", fmt::format("{:016x}", context_->points_hash)},
                              {"costs", hex_of_costs(context_->costs)}};
    return j.dump();
  }

  [[nodiscard]] bool finished() const override { return finished_; }

  void step(const Observer& observer) override {
    if (finished_) throw std::logic_error("PagmoCase::step: the case has finished");
    const auto start = Clock::now();
    const std::size_t penalized_before = context_->penalized;
    context_->generation = state_.next_generation;
    const Evolved evolved = evolve_once();
    if (!evolved.generation) return;  // pagmo stopped evaluating: finished, nothing to record
    const pagmo::vector_double costs = [&] {
      pagmo::vector_double f;
      for (const pagmo::vector_double& fi : pop_.get_f()) f.push_back(fi[0]);
      return f;
    }();
    const core::Summary summary = core::summarize(costs);
    state_.history.push_back(ga::GenerationRecord{
        .generation = state_.next_generation,
        .best_cost = context_->best.result.cost,
        .best_x = context_->best.x,
        .pop_best = summary.min,
        .pop_mean = summary.mean,
        .pop_median = summary.median,
        .pop_worst = summary.max,
        .vss_state = ga::VssState::Normal,
        .space = ga_config_.space,
        .evaluations = evolved.used,
        .cache_hits = 0,
        .penalized = context_->penalized - penalized_before,
        .wall_time_s = std::chrono::duration<double>(Clock::now() - start).count()});
    ++state_.next_generation;
    state_.best = context_->best;
    state_.evaluations = context_->evaluations;
    state_.penalized = context_->penalized;
    if (observer) observer(state_.history.back());
  }

  [[nodiscard]] std::vector<std::pair<std::string, std::string>> info() const override {
    return {
        {"pagmo_version", PAGMO_VERSION},
        {"algorithm", algorithm_.get_name()},
        {"parameters", one_line(algorithm_.get_extra_info())},
        {"evolve", "one call per generation (gen = 1), memory = true where pagmo has it"},
        {"batch_evaluator", (algorithm_name_ == "pso_gen" || algorithm_name_ == "gaco")
                                ? "core::BatchEvaluator (pagmo::bfe)"
                                : "none: pagmo evaluates serially"},
        {"algorithm_seed", std::to_string(algorithm_seed_)},
        {"budget_evaluations", std::to_string(budget_)},
        {"evaluations", std::to_string(state_.evaluations)},
        {"generations", std::to_string(state_.next_generation - 1)},
    };
  }

 private:
  /// What one evolve call did: the evaluations it used, and whether it made a generation (it
  /// did unless it evaluated nothing and was not cut by the budget).
  struct Evolved {
    std::size_t used = 0;
    bool generation = false;
  };

  /// One evolve call (gen = 1); updates the measured generation cost and finished_ (as the
  /// run ends once a whole generation no longer fits the budget).
  Evolved evolve_once() {
    const std::size_t before = context_->evaluations;
    bool budget_reached = false;
    try {
      pop_ = algorithm_.evolve(pop_);
    } catch (const BudgetReached&) {
      budget_reached = true;  // the generation is cut short: recorded, then the run ends
    }
    ++evolve_calls_;
    const Evolved evolved{context_->evaluations - before,
                          budget_reached || context_->evaluations != before};
    generation_cost_ = std::max(generation_cost_, evolved.used);
    if (budget_reached || !evolved.generation) finished_ = true;
    update_finished();
    return evolved;
  }

  void update_finished() {
    if (context_->evaluations + generation_cost_ > budget_) finished_ = true;
  }

  /// Rebuilds pagmo's state after the saved run's evolve calls (the class comment says why),
  /// and checks that it is that run's state.
  void replay(const SavedRun& saved) {
    if (saved.algorithm != algorithm_name_) {
      throw std::invalid_argument(
          fmt::format("the state of a {} run, not of {}", saved.algorithm, algorithm_name_));
    }
    if (saved.pagmo_version != PAGMO_VERSION) {
      throw std::invalid_argument(
          fmt::format("a run of pagmo {} (this build has pagmo {}, whose algorithms may differ)",
                      saved.pagmo_version, PAGMO_VERSION));
    }
    context_->costs = saved.costs;
    context_->replay_end = saved.costs.size();
    context_->replaying = true;
    int generations = 0;
    for (std::size_t call = 0; call < saved.evolve_calls; ++call) {
      if (finished_) {
        throw std::invalid_argument(
            fmt::format("the replay of pagmo's run finished after {} of the {} evolve calls saved",
                        call, saved.evolve_calls));
      }
      if (evolve_once().generation) ++generations;
    }
    context_->replaying = false;
    const std::string points = fmt::format("{:016x}", context_->points_hash);
    if (context_->replayed != saved.costs.size() || points != saved.points_hash) {
      throw std::invalid_argument(fmt::format(
          "a run that pagmo retraces: the replay asked for {} of the {} saved evaluations, "
          "points hash {} (saved {}); another pagmo build, or an edited checkpoint",
          context_->replayed, saved.costs.size(), points, saved.points_hash));
    }
    if (generations != state_.next_generation - 1 || context_->evaluations != state_.evaluations) {
      throw std::invalid_argument(fmt::format(
          "the replay made {} generations and {} evaluations, the GA state records {} and {}",
          generations, context_->evaluations, state_.next_generation - 1, state_.evaluations));
    }
  }

  std::string algorithm_name_;
  ga::GaConfig ga_config_;
  std::size_t budget_;
  unsigned algorithm_seed_;
  std::size_t generation_cost_;
  ga::GaState state_;
  std::shared_ptr<Context> context_;
  pagmo::population pop_;
  pagmo::algorithm algorithm_;
  std::size_t evolve_calls_ = 0;
  bool finished_ = false;
};

}  // namespace

void register_pagmo_baselines() noexcept {
  set_baseline_starter(&start_pagmo_baseline);
}

std::unique_ptr<BaselineCase> start_pagmo_baseline(const TuneConfig& config,
                                                   const core::EvaluationProblem& problem,
                                                   core::BatchEvaluator& evaluator,
                                                   const CheckpointContents* resume,
                                                   const BaselineCase::Observer& observer) {
  return std::make_unique<PagmoCase>(config, problem, evaluator, resume, observer);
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
