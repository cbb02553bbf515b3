#pragma once
/// Runs the cases of a tuning configuration into an output directory, one generation at a
/// time with checkpoints between them, so a killed run resumes to identical files.

#include <chrono>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "vssga/app/io/integer_range.hpp"
#include "vssga/app/io/stop_token.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"
#include "vssga/ga/ga_state.hpp"

namespace vssga::app {

/// Evaluator threads a command accepts (0: all cores); results never depend on it.
inline constexpr IntegerRange kThreadsRange{0, 1024};
/// Lane widths a command accepts (0: automatic); sim::lane_kernel_for refuses a width that
/// is not 1, 2, 4 or 8, or that this CPU cannot run.
inline constexpr IntegerRange kLanesRange{0, 8};
/// Seconds `--checkpoint-interval` accepts: up to a day.
inline constexpr double kMaxCheckpointIntervalS = 86400;

struct TuneRunOptions {
  std::size_t threads = 0;  ///< 0: all cores
  /// Gain sets simulated at once in SIMD lanes: 0 the widest this CPU runs, 1 the scalar path,
  /// 2, 4 or 8 that width; unset, the configuration's `simulation.lanes`. Like `threads`, not
  /// part of the configuration's hash: results are the same bits for every value.
  std::optional<int> lanes;
  /// Polled between generations: finish the generation, checkpoint, return 130. While a
  /// finished case's plots render it kills gnuplot; the case then returns 130 before best.json,
  /// its checkpoint kept, so a resume renders the plots and finishes it.
  StopToken stop;
  bool quiet = false;
  /// The shortest wall time between two checkpoints of a running case (`--checkpoint-interval`);
  /// zero writes one after every generation. Not part of the configuration: the results are
  /// the same bits whichever checkpoint a resume starts from.
  std::chrono::milliseconds checkpoint_interval = kCheckpointInterval;
  /// Test hook: stop (as on SIGINT) after this generation of the first unfinished case.
  std::optional<int> stop_after_generation;
  /// Where a pagmo baseline's one-at-a-time evaluations meet those of the other runs of the
  /// process with the same function (evaluation_key), to be evaluated in lanes together; null:
  /// each run evaluates its own. Not part of the configuration: the same bits either way.
  core::EvaluationRendezvous* rendezvous = nullptr;
};

/// The lane width a run uses: `lanes` when given (a run option), else the configuration's
/// `simulation.lanes`. Throws core::InputError naming `option`, or "simulation.lanes" for the
/// configuration's, for a width this CPU cannot run: callers ask before they write anything.
[[nodiscard]] int run_lanes(const TuneConfig& config, std::optional<int> lanes,
                            std::string_view option);

/// The files a finished case (one with best.json) holds besides best.json, the plots aside
/// (optional: gnuplot may be missing): written before best.json, so a case that lacks one was
/// damaged after it finished. Returns the first missing one (or one that is not a regular
/// file), nothing when the case is complete.
[[nodiscard]] std::optional<std::filesystem::path> missing_case_file(
    const std::filesystem::path& case_dir);

/// Exit status of a run: 0 when every case finished, 130 when stopped (options.stop, or the
/// test hook) after writing a checkpoint.
int run_tuning(const TuneConfig& config, const std::filesystem::path& run_dir,
               const TuneRunOptions& options);

/// One case of an in-memory run, finished.
struct TunedCase {
  int case_number = 0;
  ga::GaState state;
};

struct InMemoryTuning {
  /// The cases finished, in the configuration's order.
  std::vector<TunedCase> cases;
  /// Stopped (options.stop, or the test hook) before every case finished.
  bool stopped = false;
};

/// Python's tune(out=None): the cases of `config` run by the loop of run_tuning (case_loop.hpp,
/// the same states bit for bit) without a file: no checkpoint, no output, options.
/// checkpoint_interval unused. Refuses what run_tuning refuses before it starts (the lane
/// width, a missing baselines plugin).
[[nodiscard]] InMemoryTuning run_tuning_in_memory(const TuneConfig& config,
                                                  const TuneRunOptions& options);

}  // namespace vssga::app
