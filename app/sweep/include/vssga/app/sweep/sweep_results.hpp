#pragma once
/// results.csv and results_deterministic.csv of a sweep directory: their columns, the row of a
/// finished run (read from its run directory), and the files written and read back.

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>

#include "vssga/app/sweep/sweep_spec.hpp"
#include "vssga/app/tune/best_record.hpp"

namespace vssga::app {

/// One results.csv row: the deterministic fields and the wall time, as CSV text.
struct SweepRow {
  std::size_t index = 0;
  std::string deterministic;  ///< every column but wall_time_s, comma-separated
  std::string wall_time_s;
  friend bool operator==(const SweepRow&, const SweepRow&) = default;
};

/// The header of results.csv (`with_wall_time`) or results_deterministic.csv.
[[nodiscard]] std::string results_header(const SweepPlan& plan, bool with_wall_time);

/// The row of a finished run, read from its directory (best.json, history.csv, timing.csv).
/// Throws core::InputError naming the file when one is missing or malformed.
[[nodiscard]] SweepRow read_run_row(const SweepPlan& plan, const SweepRun& run,
                                    const std::filesystem::path& run_dir);
/// read_run_row of a run whose best.json is `best`, already read (history.csv and timing.csv
/// are read from `run_dir`).
[[nodiscard]] SweepRow read_run_row(const SweepPlan& plan, const SweepRun& run,
                                    const std::filesystem::path& run_dir, const BestRecord& best);

/// Writes results.csv and results_deterministic.csv of `rows` (sorted by index) atomically.
void write_results_files(const std::filesystem::path& dir, const SweepPlan& plan,
                         const std::map<std::size_t, SweepRow>& rows);

/// Reads a results.csv written by write_results_files (InputError naming the file).
[[nodiscard]] std::map<std::size_t, SweepRow> read_results_file(const std::filesystem::path& path);

}  // namespace vssga::app
