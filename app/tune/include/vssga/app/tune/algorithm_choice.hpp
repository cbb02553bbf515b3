#pragma once
/// The choice of optimiser (`ga.algorithm`): this project's VSS-GA, or one of pagmo's
/// single-objective algorithms run as an equal-budget baseline (docs/BASELINES.md).
///
/// This header knows no pagmo type: the baselines (app/baselines, the only code that includes
/// pagmo) install their runner here, so tune runs a baseline through a function pointer and
/// builds without pagmo. The vssga binary does not link them: require_baseline_runner()
/// loads the plugin vssga_baselines.so on first use, so a VSS-GA run never maps libpagmo.

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "vssga/app/io/stop_token.hpp"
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

/// What a baseline run hands back: the run as a GA state (history one record per generation,
/// best-so-far, evaluations), so the run directory is written by the same code as the GA's,
/// and the pagmo parameters it ran with (best.json "baseline").
struct BaselineRun {
  ga::GaState state;
  /// (name, value) pairs: algorithm, pagmo version, parameters, generations, evaluations.
  std::vector<std::pair<std::string, std::string>> info;
  /// True when `stop` was requested: the run ended between two generations, unfinished.
  bool stopped = false;
};

/// Runs one case of a baseline: `problem` (the contained tuning problem) evaluated through
/// `evaluator`, the observer called once per generation as the GA's.
using BaselineRunner = BaselineRun (*)(
    const TuneConfig& config, const core::EvaluationProblem& problem,
    core::BatchEvaluator& evaluator,
    const std::function<void(const ga::GenerationRecord&)>& observer, const StopToken& stop);

/// The plugin that holds the baselines, next to the executable (app/CMakeLists.txt).
inline constexpr const char* kBaselinesPlugin = "vssga_baselines.so";

/// Installs the runner (the plugin's entry point, or a test linking the baselines); null
/// uninstalls.
void set_baseline_runner(BaselineRunner runner) noexcept;
/// The installed runner, or null.
[[nodiscard]] BaselineRunner baseline_runner() noexcept;
/// The installed runner; if none, loads the plugin once (dlopen) and lets it install its
/// runner. Throws core::InputError ("ga.algorithm") when there is none (no pagmo build, or a
/// plugin that does not load, with dlerror's reason).
[[nodiscard]] BaselineRunner require_baseline_runner();

}  // namespace vssga::app
