#pragma once
/// Equal-budget baselines: pagmo's single-objective algorithms on the tuning problem
/// (docs/BASELINES.md). The only room that includes pagmo; this header shows no pagmo type.

#include <memory>
#include <span>
#include <vector>

#include "vssga/app/tune/algorithm_choice.hpp"

namespace vssga::app {

/// Installs start_pagmo_baseline as tune's baseline starter (set_baseline_starter).
void register_pagmo_baselines() noexcept;

/// One case of `config.ga.algorithm` (a pagmo name), a BaselineStarter: generation 0 is the
/// VSS-GA's initial population (ga::GeneticAlgorithm::initialize: individual 0 the manual
/// gains, the others drawn in the initial box from the run's streams), then each step() has
/// pagmo evolve it one generation while a whole generation fits the budget
/// evaluation_budget(config); never more evaluations than that. The algorithm's seed comes
/// from the run's master seed. With `resume`, continues the checkpointed case exactly (by
/// replaying pagmo's calls with the saved costs: pagmo_baselines.cpp says why).
[[nodiscard]] std::unique_ptr<TuningCase> start_pagmo_baseline(
    const TuneConfig& config, const core::EvaluationProblem& problem,
    core::BatchEvaluator& evaluator, const CheckpointContents* resume,
    const TuningCase::Observer& observer);

/// Test hook: the adapter's fitness of `points` (row-major, problem.dimension() each) within
/// the box `lower`..`upper`, through pagmo::problem::fitness one point at a time (`batch`
/// false) or through the pagmo batch evaluator over `evaluator` (`batch` true).
[[nodiscard]] std::vector<double> pagmo_fitness(const core::EvaluationProblem& problem,
                                                core::BatchEvaluator& evaluator,
                                                std::span<const double> lower,
                                                std::span<const double> upper,
                                                std::span<const double> points, bool batch);

}  // namespace vssga::app
