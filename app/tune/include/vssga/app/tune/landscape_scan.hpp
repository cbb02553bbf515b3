#pragma once
/// The landscape of Ev over a grid of gains (`vssga scan`): where the optimum lies before a GA
/// runs. Every grid point is one simulation on the batch evaluator (threads and lanes), so a
/// point's Ev is `vssga simulate` of its gains, bit for bit.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vssga/app/io/stop_token.hpp"
#include "vssga/app/plot/plots.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::app {

/// One axis of the grid: a common scale of the six Kp (`kp_scale`) or the six Kv (`kv_scale`)
/// of the base gains, or one gain's value (`kp1`..`kp6` [1/s^2], `kv1`..`kv6` [1/s]), from `low`
/// to `high` in `points` steps, log-spaced (default) or linear.
struct ScanAxis {
  enum class Kind { KpScale, KvScale, Kp, Kv };
  Kind kind = Kind::KpScale;
  int joint = 0;  ///< 0..5 for Kp and Kv
  double low = 0.1, high = 10;
  int points = 21;
  bool log = true;

  static constexpr int kMaxPoints = 1000;

  /// "NAME:LOW:HIGH:POINTS[:log|:lin]", e.g. "kp_scale:0.1:10:21" or "kv1:50:2000:40:lin".
  /// Throws core::InputError naming `field` with what was expected and found.
  [[nodiscard]] static ScanAxis parse(std::string_view spec, std::string_view field);
  /// The spec's name ("kp_scale", "kv3", ...).
  [[nodiscard]] std::string name() const;
  /// The grid values, low first.
  [[nodiscard]] std::vector<double> values() const;
  /// `base` with this axis at `value`.
  [[nodiscard]] sim::Gains apply(const sim::Gains& base, double value) const;
  /// Whether the axis moves Kp (else Kv).
  [[nodiscard]] bool moves_kp() const noexcept { return kind == Kind::KpScale || kind == Kind::Kp; }
  /// The joint whose gain the heat map shows: the axis's own, joint 1 (0) for a scale.
  [[nodiscard]] int plotted_joint() const noexcept {
    return kind == Kind::Kp || kind == Kind::Kv ? joint : 0;
  }
};

/// One grid point: its indices, gains and outcome.
struct ScanPoint {
  std::size_t ix = 0, iy = 0;
  sim::Gains gains;
  double ev = 0;
  bool diverged = false;
};

/// The whole scan: row-major over y then x (point iy * nx + ix).
struct Landscape {
  ScanAxis x, y;
  sim::Gains base;
  std::vector<ScanPoint> points;
  [[nodiscard]] const ScanPoint& optimum() const;  ///< lowest Ev, first in grid order on ties
};

/// Evaluates the grid on `threads` threads (0: all cores) in `lanes` (the tune option's
/// meaning). Polls `stop` between rows of the grid: a stopped scan has no points.
[[nodiscard]] Landscape scan_landscape(std::shared_ptr<const sim::Simulator> simulator,
                                       const sim::Gains& base, const ScanAxis& x, const ScanAxis& y,
                                       std::size_t threads, int lanes, StopToken stop = {});

/// Writes `dir/scan.csv` (ix, iy, kv1..kv6, kp1..kp6, Ev, diverged; one row per grid point)
/// and the heat map `dir/scan.{png,svg}` from `dir/scan_grid.dat` (log10 Ev; the optimum
/// marked; for a Kp axis against a
/// Kv axis also the Table 1 box [1000, 35000] x [50, 220] and the critical-damping curve
/// Kv = 2 sqrt(Kp), in joint 1's gains). The CSV atomically; a plot that fails is a warning.
void write_landscape(const std::filesystem::path& dir, const Landscape& landscape,
                     const std::string& title, const PlotOptions& plot_options = {});

}  // namespace vssga::app
