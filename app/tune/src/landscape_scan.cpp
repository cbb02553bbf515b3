#include "vssga/app/tune/landscape_scan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "vssga/app/io/numbers.hpp"
#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

using core::InputError;

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

constexpr const char* kSpecForm =
    "NAME:LOW:HIGH:POINTS[:log|:lin] with NAME kp_scale, kv_scale, kp1..kp6 or kv1..kv6";

}  // namespace

ScanAxis ScanAxis::parse(std::string_view spec, std::string_view field) {
  const std::vector<std::string_view> parts = split(spec, ':');
  const auto refuse = [&](const std::string& expected) {
    throw InputError(std::string(field), expected, fmt::format("\"{}\"", spec));
  };
  if (parts.size() != 4 && parts.size() != 5) refuse(kSpecForm);
  ScanAxis axis;
  const std::string_view name = parts[0];
  if (name == "kp_scale") {
    axis.kind = Kind::KpScale;
  } else if (name == "kv_scale") {
    axis.kind = Kind::KvScale;
  } else if (name.size() == 3 && (name.substr(0, 2) == "kp" || name.substr(0, 2) == "kv") &&
             name[2] >= '1' && name[2] <= '6') {
    axis.kind = name[1] == 'p' ? Kind::Kp : Kind::Kv;
    axis.joint = name[2] - '1';
  } else {
    refuse(kSpecForm);
  }
  const NumberText low = read_number(parts[1]), high = read_number(parts[2]);
  if (low.kind != NumberText::Kind::Finite || high.kind != NumberText::Kind::Finite ||
      !(low.value > 0) || !(high.value > low.value)) {
    refuse(fmt::format("{} with 0 < LOW < HIGH, finite", kSpecForm));
  }
  axis.low = low.value;
  axis.high = high.value;
  const NumberText points = read_number(parts[3]);
  if (points.kind != NumberText::Kind::Finite || points.value != std::floor(points.value) ||
      points.value < 2 || points.value > kMaxPoints) {
    refuse(fmt::format("{} with POINTS an integer in 2..{}", kSpecForm, kMaxPoints));
  }
  axis.points = static_cast<int>(points.value);
  if (parts.size() == 5) {
    if (parts[4] == "log") {
      axis.log = true;
    } else if (parts[4] == "lin") {
      axis.log = false;
    } else {
      refuse(fmt::format("{} (spacing \"log\" or \"lin\")", kSpecForm));
    }
  }
  return axis;
}

std::string ScanAxis::name() const {
  switch (kind) {
    case Kind::KpScale:
      return "kp_scale";
    case Kind::KvScale:
      return "kv_scale";
    case Kind::Kp:
      return fmt::format("kp{}", joint + 1);
    case Kind::Kv:
      return fmt::format("kv{}", joint + 1);
  }
  return "?";
}

std::vector<double> ScanAxis::values() const {
  std::vector<double> v(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    const double f = static_cast<double>(i) / (points - 1);
    v[static_cast<std::size_t>(i)] =
        log ? std::exp(std::log(low) + f * (std::log(high) - std::log(low)))
            : low + f * (high - low);
  }
  v.front() = low;  // the ends exactly as given
  v.back() = high;
  return v;
}

sim::Gains ScanAxis::apply(const sim::Gains& base, double value) const {
  sim::Gains g = base;
  switch (kind) {
    case Kind::KpScale:
      g.kp = base.kp * value;
      break;
    case Kind::KvScale:
      g.kv = base.kv * value;
      break;
    case Kind::Kp:
      g.kp[joint] = value;
      break;
    case Kind::Kv:
      g.kv[joint] = value;
      break;
  }
  return g;
}

const ScanPoint& Landscape::optimum() const {
  if (points.empty()) throw std::logic_error("Landscape::optimum of an empty scan");
  return *std::min_element(points.begin(), points.end(),
                           [](const ScanPoint& a, const ScanPoint& b) { return a.ev < b.ev; });
}

Landscape scan_landscape(std::shared_ptr<const sim::Simulator> simulator, const sim::Gains& base,
                         const ScanAxis& x, const ScanAxis& y, std::size_t threads, int lanes,
                         StopToken stop) {
  if (x.kind == y.kind && x.joint == y.joint) {
    throw InputError("--y", fmt::format("an axis other than --x ({})", x.name()), y.name());
  }
  Landscape landscape{x, y, base, {}};
  const GainTuningProblem problem(std::move(simulator), lanes);
  core::BatchEvaluator evaluator(problem, threads == 0 ? core::default_thread_count() : threads);
  const std::vector<double> xs = x.values(), ys = y.values();
  std::vector<ScanPoint> points;
  points.reserve(xs.size() * ys.size());
  std::vector<double> row(xs.size() * kGainCount);
  std::vector<core::EvaluationResult> results(xs.size());
  for (std::size_t iy = 0; iy < ys.size(); ++iy) {
    if (stop.stop_requested()) return landscape;
    for (std::size_t ix = 0; ix < xs.size(); ++ix) {
      ScanPoint p;
      p.ix = ix;
      p.iy = iy;
      p.gains = y.apply(x.apply(base, xs[ix]), ys[iy]);
      for (int i = 0; i < 6; ++i) {
        row[ix * kGainCount + static_cast<std::size_t>(i)] = p.gains.kv[i];
        row[ix * kGainCount + 6 + static_cast<std::size_t>(i)] = p.gains.kp[i];
      }
      points.push_back(p);
    }
    evaluator.evaluate(row, results);
    for (std::size_t ix = 0; ix < xs.size(); ++ix) {
      ScanPoint& p = points[iy * xs.size() + ix];
      p.ev = results[ix].cost;
      p.diverged = results[ix].penalized;
    }
  }
  landscape.points = std::move(points);
  return landscape;
}

void write_landscape(const std::filesystem::path& dir, const Landscape& landscape,
                     const std::string& title, const PlotOptions& plot_options) {
  std::string csv = "ix,iy,kv1,kv2,kv3,kv4,kv5,kv6,kp1,kp2,kp3,kp4,kp5,kp6,Ev,diverged\n";
  for (const ScanPoint& p : landscape.points) {
    csv += fmt::format("{},{}", p.ix, p.iy);
    for (int i = 0; i < 6; ++i) csv += fmt::format(",{}", p.gains.kv[i]);
    for (int i = 0; i < 6; ++i) csv += fmt::format(",{}", p.gains.kp[i]);
    csv += fmt::format(",{},{}\n", p.ev, p.diverged ? 1 : 0);
  }
  core::write_file_atomically(dir / "scan.csv", csv);
  if (landscape.points.empty()) return;

  // The heat map's coordinates: one gain of each axis (joint 1's for a scale), as log10 on a
  // log-spaced axis, so that the image's pixels are uniform; diverged points are NaN (blank).
  const auto gain_of = [](const ScanAxis& axis, const sim::Gains& g) {
    return axis.moves_kp() ? g.kp[axis.plotted_joint()] : g.kv[axis.plotted_joint()];
  };
  const auto coordinate = [](const ScanAxis& axis, double value) {
    return axis.log ? std::log10(value) : value;
  };
  const ScanAxis& x = landscape.x;
  const ScanAxis& y = landscape.y;
  std::string grid;
  std::size_t last_iy = 0;
  for (const ScanPoint& p : landscape.points) {
    if (p.iy != last_iy) grid += '\n';  // gnuplot's blank line between scan lines
    last_iy = p.iy;
    grid += fmt::format("{} {} {}\n", coordinate(x, gain_of(x, p.gains)),
                        coordinate(y, gain_of(y, p.gains)),
                        p.diverged ? std::string("NaN") : fmt::format("{}", std::log10(p.ev)));
  }
  core::write_file_atomically(dir / "scan_grid.dat", grid);
  const auto label = [](const ScanAxis& axis) {
    const int joint = axis.plotted_joint() + 1;
    const std::string gain =
        axis.moves_kp() ? fmt::format("Kp_{} [1/s^2]", joint) : fmt::format("Kv_{} [1/s]", joint);
    return axis.log ? "log10 " + gain : gain;
  };
  const ScanPoint& best = landscape.optimum();
  std::string extras;
  if (x.moves_kp() && !y.moves_kp()) {
    // Table 1's box and the critical-damping curve Kv = 2 sqrt(Kp), in the plot's coordinates.
    extras = fmt::format(
        "set object 1 rectangle from {},{} to {},{} front fillstyle empty border lc rgb "
        "'white' lw 2\n",
        coordinate(x, 1000.0), coordinate(y, 50.0), coordinate(x, 35000.0), coordinate(y, 220.0));
    const std::string kp = x.log ? "10**x" : "x";
    extras += fmt::format("critical(x) = {}\n", y.log ? fmt::format("log10(2*sqrt({}))", kp)
                                                      : fmt::format("2*sqrt({})", kp));
  }
  const double x0 = coordinate(x, gain_of(x, landscape.points.front().gains));
  const double x1 = coordinate(x, gain_of(x, landscape.points.back().gains));
  const double y0 = coordinate(y, gain_of(y, landscape.points.front().gains));
  const double y1 = coordinate(y, gain_of(y, landscape.points.back().gains));
  const std::string commands = fmt::format(
      "set title {}\nset xlabel {}\nset ylabel {}\nset cblabel 'log10 Ev'\n"
      "set key bottom right opaque\nset datafile missing 'NaN'\n"
      "set xrange [{}:{}]\nset yrange [{}:{}]\nset palette rgbformulae 33,13,10\n{}"
      "plot {} using 1:2:3 with image notitle{}, '-' using 1:2 with points pt 7 ps 2 "
      "lc rgb 'black' title {}\n{} {}\ne",
      gnuplot_text(title), gnuplot_text(label(x)), gnuplot_text(label(y)), x0, x1, y0, y1, extras,
      gnuplot_file("scan_grid.dat"),
      extras.empty() ? ""
                     : ", critical(x) with lines lc rgb 'cyan' dt 2 lw 2 title 'Kv = 2 sqrt(Kp)'",
      gnuplot_text(fmt::format("optimum, Ev {:.4f}", best.ev)),
      coordinate(x, gain_of(x, best.gains)), coordinate(y, gain_of(y, best.gains)));
  (void)render_plot(dir, "scan", commands, plot_options);
}

}  // namespace vssga::app
