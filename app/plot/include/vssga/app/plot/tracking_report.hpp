#pragma once
/// The record of one simulation as files: trajectory CSV and tracking plots.

#include <filesystem>
#include <string>
#include <vector>

#include "vssga/app/plot/plots.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// Collects every sample of a run (t = 0 and each 10 ms).
class TraceRecorder : public sim::TraceSink {
 public:
  void record(const sim::TraceSample& sample) override { samples_.push_back(sample); }
  [[nodiscard]] const std::vector<sim::TraceSample>& samples() const noexcept { return samples_; }

 private:
  std::vector<sim::TraceSample> samples_;
};

/// Writes `<prefix>trajectory.csv` (t, desired xyz, actual xyz, error xyz, q, qd, tau) and the
/// plots `<prefix>path` (desired vs actual in the case's plane) and `<prefix>error` (error norm
/// against time), PNG and SVG, into `dir`. `prefix` is vssga's ("" or "best_"); `title` may
/// be any text (gnuplot_text). The CSV is written atomically (throws InputError on failure);
/// a plot that cannot be rendered is a warning (render_plot), under `plot_options`. Returns
/// whether both plots were rendered.
bool write_tracking_report(const std::filesystem::path& dir, const std::string& prefix,
                           const std::vector<sim::TraceSample>& samples, sim::PathPlane plane,
                           const std::string& title, const PlotOptions& plot_options = {});

}  // namespace vssga::app
