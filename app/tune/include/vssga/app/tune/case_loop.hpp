#pragma once
/// The loop of one case of a tuning run, shared by `vssga tune` (run_tuning, which keeps a
/// checkpoint and writes the case's files) and Python's tune(out=None) (in memory): the case's
/// simulator and problem, the case of the configuration's algorithm, one generation per step
/// until it finishes or a stop is requested, progress and failed evaluations reported.

#include <cstddef>
#include <optional>
#include <string>

#include "vssga/app/io/stop_token.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/progress_display.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/app/tune/tuning_case.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"
#include "vssga/sim/robot_model.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// A checkpoint to continue a case from, and its name in errors ("checkpoint PATH").
struct ResumePoint {
  CheckpointContents contents;
  std::string name;
};

/// What a case does besides its loop: run_tuning's run directory keeps the checkpoint and
/// writes the outputs; an in-memory run keeps the final state.
class CaseRecorder {
 public:
  virtual ~CaseRecorder() = default;
  /// The checkpoint to continue from (checked to be of this configuration, case and
  /// algorithm), or none to start from generation 0.
  [[nodiscard]] virtual std::optional<ResumePoint> resume_point() = 0;
  /// Once the case has started: from generation 0 (`resumed` false) or from resume_point().
  virtual void started(const TuningCase& tuning_case, bool resumed) = 0;
  /// After every generation.
  virtual void stepped(const TuningCase& tuning_case) = 0;
  /// On a stop request before the case finished (the display's live line already ended);
  /// `failures`: evaluations of this session given the penalty.
  virtual void stopped(const TuningCase& tuning_case, std::size_t failures) = 0;
  /// On a stop request during generation 0 of a new case: there is no state to keep (a resume
  /// starts the case again).
  virtual void stopped_before_start() = 0;
  /// Once the case has run its last generation, on the simulator of its best gains. Returns
  /// false when a stop request interrupted what it does: the case then ends as stopped.
  [[nodiscard]] virtual bool finished(const TuningCase& tuning_case,
                                      const sim::Simulator& simulator) = 0;
};

/// One case to run and what it runs with.
struct CaseRun {
  const TuneConfig& config;
  /// The plant (tuning_robot); the controller's model is it with the model error.
  const sim::RobotModel& robot;
  int case_number = 0;
  /// Cases of the run after this one, for the job's ETA.
  std::size_t cases_after = 0;
  /// Evaluator threads (> 0) and the lane width (run_lanes).
  std::size_t threads = 1;
  int lanes = 0;
  /// Polled between generations, with the test hook `stop_after_generation` (stop after that
  /// generation, as on SIGINT).
  StopToken stop;
  std::optional<int> stop_after_generation;
  ProgressDisplay& display;
  /// Where a pagmo baseline's single evaluations meet other runs' (TuneRunOptions); null: none.
  core::EvaluationRendezvous* rendezvous = nullptr;
};

enum class CaseEnd { Finished, Stopped };

/// Runs `run`: its simulator (make_case_simulator), the tuning problem with failed
/// evaluations contained (the penalty, the first one logged), the batch evaluator, the case
/// of the configuration's algorithm (start_tuning_case, from recorder.resume_point()), then
/// steps until the case finishes or a stop is requested, telling `recorder` of each step.
/// Throws what these throw (core::InputError for a checkpoint that cannot be continued).
CaseEnd run_case(const CaseRun& run, CaseRecorder& recorder);

}  // namespace vssga::app
