#include "vssga/app/tune/case_loop.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>

#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/tune/algorithm_choice.hpp"
#include "vssga/app/tune/case_progress.hpp"
#include "vssga/app/tune/case_simulator.hpp"
#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/app/tune/scenario_problem.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"

namespace vssga::app {

CaseEnd run_case(const CaseRun& run, CaseRecorder& recorder) {
  const TuneConfig& config = run.config;
  // A run over scenarios evaluates each gain set on all of them; the tracking plots show the
  // first scenario.
  std::shared_ptr<const sim::Simulator> simulator;
  std::unique_ptr<const core::EvaluationProblem> simulation_problem;
  if (run.case_number == layout::kScenarioCase) {
    auto simulators = make_scenario_simulators(config, config.scenarios, run.robot);
    simulator = simulators.front();
    simulation_problem = std::make_unique<const ScenarioProblem>(
        std::move(simulators), make_scenario_objective(config, config.scenarios), run.lanes);
  } else {
    simulator = make_case_simulator(config, run.robot, run.case_number);
    simulation_problem = std::make_unique<const GainTuningProblem>(simulator, run.lanes);
  }
  // An evaluation that throws or returns a non-finite Ev gets the penalty (and counts as
  // diverged) instead of ending the run; the first one is logged with its gains.
  const core::ContainedProblem problem(*simulation_problem, config.simulation.penalty,
                                       log_first_failure(run.case_number));
  // A pagmo baseline asks for one point at a time (de, sade, sga, cmaes, xnes): given a
  // rendezvous, it waits there for the other runs of the same function, and their points go
  // to the lanes together (of no use on the scalar path). Its batches (generation 0, restarts,
  // pso_gen's and gaco's generations) go to the lanes through `evaluator` as before, and a run
  // that never asks for a single point never takes a seat.
  std::optional<core::RendezvousProblem> seat;
  if (run.rendezvous != nullptr && is_baseline(config) && problem.batch_width() > 1) {
    seat.emplace(*run.rendezvous, evaluation_key(config, run.case_number), problem, run.threads);
  }
  const core::EvaluationProblem& case_problem =
      seat ? static_cast<const core::EvaluationProblem&>(*seat) : problem;
  // Once the case asks for no more points, the others stop waiting for it.
  const auto leave_rendezvous = [&seat] {
    if (seat) seat->leave();
  };
  core::BatchEvaluator evaluator(case_problem, run.threads);
  // A stop gives up the VSS-GA's generation in hand (the step's strong guarantee keeps the
  // state before it); pagmo's state cannot be rolled back, so a baseline ends its generation.
  if (!is_baseline(config)) evaluator.stop_when(run.stop.flag());
  const ga::SearchSpace original = make_ga_config(config).space;
  CaseProgress progress(config, original, run.case_number, run.cases_after, run.display);
  const TuningCase::Observer observer = [&progress](const ga::GenerationRecord& r) {
    progress.record(r);
  };

  std::optional<ResumePoint> resume = recorder.resume_point();
  std::unique_ptr<TuningCase> tuning_case;
  try {
    tuning_case = resume
                      ? start_tuning_case(config, case_problem, evaluator, &resume->contents,
                                          resume->name, observer)
                      : start_tuning_case(config, case_problem, evaluator, nullptr, {}, observer);
  } catch (const core::BatchStopped&) {  // in generation 0: no state yet
    run.display.close_line();
    recorder.stopped_before_start();
    return CaseEnd::Stopped;
  }
  if (resume) progress.resumed(tuning_case->state().evaluations);
  recorder.started(*tuning_case, resume.has_value());
  resume.reset();  // a resumed state lives in the case now

  while (true) {
    const bool hook = run.stop_after_generation &&
                      tuning_case->state().next_generation - 1 >= *run.stop_after_generation;
    if (run.stop.stop_requested() || hook) {
      leave_rendezvous();
      run.display.close_line();
      recorder.stopped(*tuning_case, problem.failures());
      return CaseEnd::Stopped;
    }
    if (tuning_case->finished()) break;
    try {
      tuning_case->step(observer);
    } catch (const core::BatchStopped&) {
      continue;  // the state is the one before the step: the stop above checkpoints it
    }
    recorder.stepped(*tuning_case);
  }
  leave_rendezvous();
  // The live line stays open through what the recorder does (the plots): finish_case replaces
  // it with the case's final line, and anything logged meanwhile ends it first.
  if (!recorder.finished(*tuning_case, *simulator)) return CaseEnd::Stopped;
  const ga::GaState& state = tuning_case->state();
  if (problem.failures() > 0) {
    spdlog::warn(
        "{}: {} evaluations failed (exception or non-finite Ev) and were given "
        "the penalty {}",
        layout::case_label(run.case_number), problem.failures(), config.simulation.penalty);
  }
  run.display.finish_case(fmt::format("{}: best Ev {:.6f} after {} evaluations ({} cache hits)",
                                      layout::case_label(run.case_number), state.best.result.cost,
                                      state.evaluations, state.cache_hits));
  return CaseEnd::Finished;
}

}  // namespace vssga::app
