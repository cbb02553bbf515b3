#pragma once
/// The files of a tuning run (every one written to a temporary name and renamed):
/// per case `history.csv`, `transitions.csv`, `best.json`, `timing.csv` (wall time: the only
/// non-deterministic file) and plots; per run `summary.md` and `summary.csv`.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "vssga/app/plot/plots.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/ga/ga_state.hpp"

namespace vssga::app {

/// history.csv, transitions.csv, timing.csv of a case directory.
void write_history_files(const std::filesystem::path& case_dir, const ga::GaState& state);

/// best.json: Ev, kp, kv, diverged, seed, generations, evaluations, version, config hash;
/// for a pagmo baseline also "algorithm" and "baseline" (the (name, value) pairs of
/// `baseline_info`: what pagmo ran). A VSS-GA run's best.json is as before (no "algorithm").
void write_best_json(const std::filesystem::path& case_dir, const ga::GaState& state,
                     const TuneConfig& config, int case_number, const std::string& hash,
                     const std::vector<std::pair<std::string, std::string>>& baseline_info = {});

/// Convergence plot (best Ev per generation, NARROWED generations shaded) and the gains plot
/// (best Kv_i against Kp_i with the critical damping curve Kv = 2 sqrt(Kp)). A plot that cannot
/// be rendered (or is stopped, or times out) is a warning (render_plot), never an error.
void write_tune_plots(const std::filesystem::path& case_dir, const ga::GaState& state,
                      int case_number, const PlotOptions& plot_options = {});

/// summary.md and summary.csv from the best.json of every case of the run (Table 2 layout).
void write_summary(const std::filesystem::path& run_dir, const TuneConfig& config);

}  // namespace vssga::app
