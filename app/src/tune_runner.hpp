#pragma once
/// Runs the cases of a tuning configuration into an output directory, one generation at a
/// time with a checkpoint after each, so a killed run resumes to identical files.

#include <atomic>
#include <filesystem>
#include <optional>

#include "tune_config.hpp"

namespace vssga::app {

struct TuneRunOptions {
  std::size_t threads = 0;  ///< 0: all cores
  bool quiet = false;
  /// Test hook: stop (as on SIGINT) after this generation of the first unfinished case.
  std::optional<int> stop_after_generation;
};

/// Exit status of a run: 0 when every case finished, 130 when stopped by a signal (or the
/// test hook) after writing a checkpoint.
int run_tuning(const TuneConfig& config, const std::filesystem::path& run_dir,
               const TuneRunOptions& options);

/// Set by SIGINT/SIGTERM: finish the current generation, checkpoint, exit 130.
std::atomic<bool>& stop_requested();
void install_stop_handlers();

}  // namespace vssga::app
