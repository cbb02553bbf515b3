#pragma once
/// The choice of optimiser (`ga.algorithm`): this project's VSS-GA, or one of pagmo's
/// single-objective algorithms run as an equal-budget baseline (docs/BASELINES.md).
///
/// This header knows no pagmo type: the baselines (app/baselines, the only code that includes
/// pagmo) install their starter here, so tune runs a baseline through a function pointer and
/// builds without pagmo. The vssga binary does not link them: require_baseline_starter()
/// loads the plugin vssga_baselines.so on first use, so a VSS-GA run never maps libpagmo.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/app/tune/tuning_case.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/evaluation_problem.hpp"

namespace vssga::app {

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

/// What a case's progress line and its checkpoints count: the VSS-GA's generations, each about
/// a population of evaluations; a pagmo baseline's evaluations, as its generations may cost
/// one evaluation each (sea, docs/BASELINES.md).
enum class WorkUnit { Generation, Evaluation };

/// Generation for the VSS-GA, Evaluation for a pagmo baseline.
[[nodiscard]] WorkUnit work_unit(const TuneConfig& config);

/// Starts one case of a pagmo `config.ga.algorithm` on `problem` (the contained tuning problem),
/// evaluated through `evaluator`: with `resume` null from generation 0 (evaluated, reported to
/// `observer`), otherwise from that checkpoint, which must hold a state of this algorithm;
/// one that cannot be continued exactly throws std::invalid_argument saying why. `problem`
/// and `evaluator` must outlive the case.
using BaselineStarter = std::unique_ptr<TuningCase> (*)(const TuneConfig& config,
                                                        const core::EvaluationProblem& problem,
                                                        core::BatchEvaluator& evaluator,
                                                        const CheckpointContents* resume,
                                                        const TuningCase::Observer& observer);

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

/// The case of `config.ga.algorithm` on `problem` (the contained tuning problem), evaluated
/// through `evaluator`: a GaCase for the VSS-GA, the installed baseline's case otherwise
/// (require_baseline_starter). From generation 0 with `resume` null (a baseline's reported to
/// `observer`), otherwise from that checkpoint, whose state the case may take over; one that
/// cannot be continued exactly is refused as core::InputError naming `resume_name`.
/// `problem` and `evaluator` must outlive the case.
[[nodiscard]] std::unique_ptr<TuningCase> start_tuning_case(const TuneConfig& config,
                                                            const core::EvaluationProblem& problem,
                                                            core::BatchEvaluator& evaluator,
                                                            CheckpointContents* resume,
                                                            const std::string& resume_name,
                                                            const TuningCase::Observer& observer);

}  // namespace vssga::app
