#pragma once
/// The record of one simulation as files: trajectory CSV and tracking plots.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "vssga/app/plot/plots.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// Collects every sample of a run (t = 0 and each error sample), or t = 0 and every n-th servo
/// step (sim::TraceSink::record_every_steps).
class TraceRecorder : public sim::TraceSink {
 public:
  explicit TraceRecorder(std::size_t every_steps = 0) : every_steps_(every_steps) {}
  void record(const sim::TraceSample& sample) override { samples_.push_back(sample); }
  [[nodiscard]] std::size_t record_every_steps() const override { return every_steps_; }
  [[nodiscard]] const std::vector<sim::TraceSample>& samples() const noexcept { return samples_; }

 private:
  std::size_t every_steps_;
  std::vector<sim::TraceSample> samples_;
};

/// What the tracking report says of the servo loop: whether to write its columns (a loop other
/// than the ideal one), and the torque limits drawn in the torque plot (the PUMA 560's maximum
/// torques, dashed, when the loop sets none).
struct TrackingServo {
  bool servo_columns = false;
  std::array<double, 6> torque_limit_nm{
      sim::ServoLoopConfig::kNoLimit, sim::ServoLoopConfig::kNoLimit,
      sim::ServoLoopConfig::kNoLimit, sim::ServoLoopConfig::kNoLimit,
      sim::ServoLoopConfig::kNoLimit, sim::ServoLoopConfig::kNoLimit};
};

/// The tracking report's view of a simulator's loop.
[[nodiscard]] TrackingServo tracking_servo(const sim::SimulationConfig& config);

/// Writes `<prefix>trajectory.csv` (t, desired xyz, actual xyz, error xyz, q, qd, tau applied;
/// with `servo.servo_columns` also the measured angles q_m, estimated velocities qd_e and
/// commanded torques tau_c, appended) and the plots `<prefix>path` (desired vs actual in the
/// case's plane), `<prefix>error` (error norm against time) and `<prefix>torque` (the six
/// applied torques with their limits), PNG and SVG, into `dir`. `prefix` is vssga's ("" or
/// "best_"); `title` may be any text (gnuplot_text). The CSV is written atomically (throws
/// InputError on failure); a plot that cannot be rendered is a warning (render_plot), under
/// `plot_options`. Returns whether every plot was rendered.
bool write_tracking_report(const std::filesystem::path& dir, const std::string& prefix,
                           const std::vector<sim::TraceSample>& samples, sim::PathPlane plane,
                           const std::string& title, const PlotOptions& plot_options = {},
                           const TrackingServo& servo = {});

}  // namespace vssga::app
