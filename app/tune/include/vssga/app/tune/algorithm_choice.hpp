#pragma once
/// The choice of optimiser (`ga.algorithm`): this project's VSS-GA, or one of pagmo's
/// single-objective algorithms run as an equal-budget baseline (docs/BASELINES.md).
///
/// This header knows no pagmo type: the baselines (app/baselines, the only code that includes
/// pagmo) install their starter here, so tune runs a baseline through a function pointer and
/// builds without pagmo. The vssga binary does not link them: require_baseline_starter()
/// loads the plugin vssga_baselines.so on first use, so a VSS-GA run never maps libpagmo.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/evaluation_problem.hpp"
#include "vssga/ga/ga_state.hpp"

namespace vssga::app {

/// The default: this project's GA.
inline constexpr const char* kVssGaAlgorithm = "vss-ga";

/// Every valid value of ga.algorithm: "vss-ga" first, then pagmo's algorithms.
[[nodiscard]] const std::vector<std::string>& algorithm_names();

/// True when the configuration runs a pagmo baseline rather than the VSS-GA.
[[nodiscard]] bool is_baseline(const TuneConfig& config);

/// Part of TuneConfig::validate: an unknown ga.algorithm names the valid ones; with a pagmo
/// algorithm every setting of the VSS-GA alone (any [vss] key, ga.elites, ga.tournament_size
/// and the crossover, swap and mutation probabilities) must keep its default, or it is refused
/// naming the field; the population must be at least the algorithm's minimum.
void check_algorithm_settings(const TuneConfig& config);

/// The evaluations a case may spend, generation 0 included: ga.population x
/// (ga.generations + 1). A baseline spends them all, whatever its generations cost (docs/
/// BASELINES.md); the VSS-GA never spends more (elites and cache hits are not evaluated).
[[nodiscard]] std::size_t evaluation_budget(const TuneConfig& config);

/// One case of a baseline in progress. The tune runner drives it as it drives the VSS-GA: one
/// generation per step(), a stop request honoured between two, a checkpoint of state() and
/// saved_state(), and a resume from that checkpoint (BaselineStarter) that continues exactly.
class BaselineCase {
 public:
  using Observer = std::function<void(const ga::GenerationRecord&)>;

  virtual ~BaselineCase() = default;
  /// The run so far as a GA state, so that the run directory and the checkpoint are written
  /// by the same code as the GA's: one history record per generation, best-so-far, counts, and
  /// generation 0's population (the VSS-GA's initial one).
  [[nodiscard]] virtual const ga::GaState& state() const = 0;
  /// What a checkpoint needs besides state() to continue this case; opaque to tune.
  [[nodiscard]] virtual std::string saved_state() const = 0;
  /// True when no further generation fits the budget, or pagmo stopped evaluating.
  [[nodiscard]] virtual bool finished() const = 0;
  /// Runs one generation; `observer` gets its record. Throws std::logic_error when finished().
  virtual void step(const Observer& observer) = 0;
  /// (name, value) pairs for best.json "baseline": what pagmo ran (algorithm, pagmo version,
  /// parameters, generations, evaluations).
  [[nodiscard]] virtual std::vector<std::pair<std::string, std::string>> info() const = 0;
};

/// Starts one case of `config.algorithm` on `problem` (the contained tuning problem), evaluated
/// through `evaluator`: with `resume` null from generation 0 (evaluated, reported to
/// `observer`), otherwise from that checkpoint, which must hold a state of this algorithm;
/// one that cannot be continued exactly throws std::invalid_argument saying why. `problem`
/// and `evaluator` must outlive the case.
using BaselineStarter = std::unique_ptr<BaselineCase> (*)(const TuneConfig& config,
                                                          const core::EvaluationProblem& problem,
                                                          core::BatchEvaluator& evaluator,
                                                          const CheckpointContents* resume,
                                                          const BaselineCase::Observer& observer);

/// The plugin that holds the baselines, next to the executable (app/CMakeLists.txt).
inline constexpr const char* kBaselinesPlugin = "vssga_baselines.so";

/// Installs the starter (the plugin's entry point, or a test linking the baselines); null
/// uninstalls.
void set_baseline_starter(BaselineStarter starter) noexcept;
/// The installed starter, or null.
[[nodiscard]] BaselineStarter baseline_starter() noexcept;
/// The installed starter; if none, loads the plugin once (dlopen) and lets it install its
/// starter. Throws core::InputError ("ga.algorithm") when there is none (no pagmo build, or a
/// plugin that does not load, with dlerror's reason).
[[nodiscard]] BaselineStarter require_baseline_starter();

}  // namespace vssga::app
