#include "vssga/app/tune/tune_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

#include "vssga/app/io/markdown_text.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/plot/plots.hpp"
#include "vssga/app/tune/best_record.hpp"
#include "vssga/core/atomic_file.hpp"

namespace vssga::app {

namespace {
const char* kAxes[6] = {"1", "2", "3", "4", "5", "6"};

/// Intervals of `space` reaching beyond `original`'s.
std::size_t intervals_beyond(const ga::SearchSpace& space, const ga::SearchSpace& original) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < space.dimension() && i < original.dimension(); ++i) {
    const ga::Interval& a = space.interval(i);
    const ga::Interval& o = original.interval(i);
    if (a.lo < o.lo || a.hi > o.hi) ++n;
  }
  return n;
}
}  // namespace

namespace {
/// A run over scenarios: the best gains' Ev per scenario beside the aggregate.
std::string scenario_summary(const TuneConfig& config, const BestRecord& best) {
  std::string md = fmt::format(
      "\nOne gain set over {} scenarios, objective \"{}\"{}: Ev = {:.6g}.\n\n"
      "| scenario | use | Ev |\n|---|---|---|\n",
      config.scenarios.size(), to_word(config.run.objective),
      config.run.objective == Objective::Quantile ? fmt::format(" at level {}", config.run.quantile)
                                                  : std::string(),
      best.ev);
  const auto rows = [&md](const std::vector<Scenario>& list, const std::vector<double>& ev,
                          const char* use) {
    for (std::size_t i = 0; i < list.size() && i < ev.size(); ++i)
      md +=
          fmt::format("| {} | {} | {:.6g} |\n", markdown_text(scenario_label(list[i])), use, ev[i]);
  };
  rows(config.scenarios, best.scenario_ev, "tuning");
  rows(config.validation, best.validation_ev, "validation");
  return md;
}
}  // namespace

int underdamped_axes(std::span<const double> x) {
  int n = 0;
  for (std::size_t i = 0; i < 6 && i + 6 < x.size(); ++i) {
    if (x[i] < 2.0 * std::sqrt(x[i + 6])) ++n;
  }
  return n;
}

std::vector<std::string> genes_outside(std::span<const double> x, const ga::SearchSpace& original) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < x.size() && i < original.dimension(); ++i) {
    const ga::Interval& in = original.interval(i);
    if (!(in.lo <= x[i] && x[i] <= in.hi)) {
      out.push_back(fmt::format("{}{}", i < 6 ? "kv" : "kp", kAxes[i % 6]));
    }
  }
  return out;
}

namespace {

/// history.csv's header line (no newline); `validation_ev` is the last column when present.
std::string history_header(bool with_validation) {
  std::string header =
      "generation,best_ev,pop_best_ev,pop_mean_ev,pop_median_ev,pop_worst_ev,vss_state";
  for (const char* kind : {"kv", "kp"}) {
    for (const char* axis : kAxes) header += fmt::format(",{}{}", kind, axis);
  }
  header += ",evaluations,cache_hits,diverged";
  for (const char* kind : {"kv", "kp"}) {
    for (const char* axis : kAxes) header += fmt::format(",{0}{1}_lo,{0}{1}_hi", kind, axis);
  }
  header += with_validation ? ",best_outside,validation_ev" : ",best_outside";
  return header;
}

}  // namespace

void write_history_files(const std::filesystem::path& case_dir, const ga::GaState& state,
                         const ga::SearchSpace& original, std::span<const double> validation_ev) {
  assert(validation_ev.empty() || validation_ev.size() == state.history.size());
  std::string history = history_header(!validation_ev.empty()) + "\n";
  std::string timing = "generation,wall_time_s,evaluations_per_s\n";
  for (std::size_t row = 0; row < state.history.size(); ++row) {
    const ga::GenerationRecord& r = state.history[row];
    history += fmt::format("{},{},{},{},{},{},{}", r.generation, r.best_cost, r.pop_best,
                           r.pop_mean, r.pop_median, r.pop_worst, ga::to_string(r.vss_state));
    for (const double v : r.best_x) history += fmt::format(",{}", v);
    history += fmt::format(",{},{},{}", r.evaluations, r.cache_hits, r.penalized);
    for (const ga::Interval& i : r.space.intervals()) history += fmt::format(",{},{}", i.lo, i.hi);
    history += fmt::format(",{}", original.count_outside(r.best_x));
    history += validation_ev.empty() ? "\n" : fmt::format(",{}\n", validation_ev[row]);
    const double rate = r.wall_time_s > 0 ? static_cast<double>(r.evaluations) / r.wall_time_s : 0;
    timing += fmt::format("{},{:.6f},{:.2f}\n", r.generation, r.wall_time_s, rate);
  }
  core::write_file_atomically(case_dir / layout::kHistory, history);
  core::write_file_atomically(case_dir / layout::kTiming, timing);

  std::string transitions = "generation,from,to";
  for (const char* kind : {"kv", "kp"}) {
    for (const char* axis : kAxes) transitions += fmt::format(",{0}{1}_lo,{0}{1}_hi", kind, axis);
  }
  transitions += ",best_outside,space_outside\n";
  for (const ga::Transition& t : state.transitions) {
    transitions +=
        fmt::format("{},{},{}", t.generation, ga::to_string(t.from), ga::to_string(t.to));
    for (const ga::Interval& i : t.space_after.intervals())
      transitions += fmt::format(",{},{}", i.lo, i.hi);
    // The centre of a narrowing is the best of that generation (history[generation]).
    const auto g = static_cast<std::size_t>(t.generation);
    const std::size_t best_outside =
        g < state.history.size() ? original.count_outside(state.history[g].best_x) : 0;
    transitions += fmt::format(",{},{}\n", best_outside, intervals_beyond(t.space_after, original));
  }
  core::write_file_atomically(case_dir / layout::kTransitions, transitions);
}

void write_best_json(const std::filesystem::path& case_dir, const ga::GaState& state,
                     const TuneConfig& config, int case_number, const std::string& hash,
                     const std::vector<std::pair<std::string, std::string>>& baseline_info,
                     const sim::SimulationOutcome* best_outcome, std::vector<double> scenario_ev,
                     std::vector<double> validation_ev) {
  BestRecord record = make_best_record(state, config, case_number, hash, baseline_info);
  record.scenario_ev = std::move(scenario_ev);
  record.validation_ev = std::move(validation_ev);
  if (best_outcome != nullptr && !config.simulation.servo.loop().ideal()) {
    record.servo = servo_outcome(*best_outcome);
  }
  core::write_file_atomically(case_dir / layout::kBest, best_json_text(record));
}

void write_tune_plots(const std::filesystem::path& case_dir, const ga::GaState& state,
                      const ga::SearchSpace& original, int case_number,
                      const PlotOptions& plot_options, std::span<const double> validation_ev) {
  double lo = 1e300, hi = -1e300;
  for (const ga::GenerationRecord& r : state.history) {
    lo = std::min(lo, r.best_cost);
    hi = std::max(hi, r.best_cost);
  }
  const double margin = std::max(1e-12, (hi - lo) * 0.05);
  // Relative to case_dir, gnuplot's working directory: no path of the user's enters the script.
  const std::string data = gnuplot_file(layout::kHistory);
  // The validation aggregate is history.csv's last column: its number is read off the header
  // that write_history_files writes, so the two cannot drift apart.
  const std::string header = history_header(true);
  const auto validation_column = std::count(header.begin(), header.end(), ',') + 1;
  const std::string validation_curve =
      validation_ev.empty() ? std::string()
                            : fmt::format(
                                  ", '' every ::1 using 1:{} axes x1y2 with steps lw 2 lc rgb "
                                  "'#008800' title 'validation Ev of the best (right axis)'",
                                  validation_column);
  render_plot(
      case_dir, "convergence",
      fmt::format("set datafile separator ','\nset title '{}: best Ev per generation "
                  "(shaded: NARROWED search space)'\nset xlabel 'generation'\n"
                  "set ylabel 'best Ev'\nset grid\nset yrange [{}:{}]\n{}"
                  "set style fill transparent solid 0.25 noborder\nset boxwidth 1\n"
                  "plot {} every ::1 using 1:(strcol(7) eq 'narrowed' ? {} : 1/0) with boxes "
                  "lc rgb '#9999ff' title 'NARROWED', '' every ::1 using 1:2 with steps lw 2 "
                  "lc rgb '#cc0000' title 'best Ev'{}",
                  layout::case_label(case_number), lo - margin, hi + margin,
                  validation_ev.empty() ? "" : "set y2label 'validation Ev'\nset y2tics\n", data,
                  hi + margin, validation_curve),
      plot_options);
  std::string points;
  for (int i = 0; i < 6; ++i) {
    points += fmt::format("{} {} {}\n", state.best.x[static_cast<std::size_t>(i) + 6],
                          state.best.x[static_cast<std::size_t>(i)], i + 1);
  }
  // The axes cover the original space (as before: [0, 36000] x [0, 400] for the default one)
  // and every best gain, which a recentred run may carry past the original bounds.
  double kp_hi = 36000, kv_hi = 400, kp_lo = 1e300, kp_box_hi = 0, kv_lo = 1e300, kv_box_hi = 0;
  for (std::size_t i = 0; i < 6 && i + 6 < original.dimension(); ++i) {
    kv_lo = std::min(kv_lo, original.interval(i).lo);
    kv_box_hi = std::max(kv_box_hi, original.interval(i).hi);
    kp_lo = std::min(kp_lo, original.interval(i + 6).lo);
    kp_box_hi = std::max(kp_box_hi, original.interval(i + 6).hi);
  }
  kp_hi = std::max(kp_hi, kp_box_hi * 1.03);
  kv_hi = std::max(kv_hi, kv_box_hi * 1.1);
  for (std::size_t i = 0; i < 6; ++i) {
    kp_hi = std::max(kp_hi, state.best.x[i + 6] * 1.05);
    kv_hi = std::max(kv_hi, state.best.x[i] * 1.1);
  }
  const std::size_t outside = original.count_outside(state.best.x);
  render_plot(
      case_dir, "gains",
      fmt::format("set title '{}: best gains (below the curve: under-damped; {} outside the "
                  "original space, dashed)'\n"
                  "set xlabel 'Kp_i'\nset ylabel 'Kv_i'\nset grid\nset xrange [0:{}]\n"
                  "set yrange [0:{}]\nset key top left\nset samples 500\n"
                  "set object 1 rect from {},{} to {},{} fs empty border lc rgb '#888888' dt 2\n"
                  "$best << EOD\n{}EOD\n"
                  "plot 2*sqrt(x) lw 2 title 'critical damping Kv = 2 sqrt(Kp)', "
                  "$best using 1:2 with points pt 7 ps 1.5 title 'best (Kp_i, Kv_i)', "
                  "$best using 1:2:(sprintf('%d', $3)) with labels offset 1,1 notitle",
                  layout::case_label(case_number), outside, kp_hi, kv_hi, kp_lo, kv_lo, kp_box_hi,
                  kv_box_hi, points),
      plot_options);
}

void write_summary(const std::filesystem::path& run_dir, const TuneConfig& config) {
  std::string md =
      "# vssga tune: best Ev per case\n\n| case | Ev | diverged | generations | "
      "evaluations | Kv | Kp | under-damped axes | gains outside the original space |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  std::string csv = "case,Ev,diverged,generations,evaluations";
  for (const char* kind : {"kv", "kp"}) {
    for (const char* axis : kAxes) csv += fmt::format(",{}{}", kind, axis);
  }
  csv += ",underdamped,gains_outside\n";
  const ga::SearchSpace original = make_ga_config(config).space;
  int underdamped_total = 0;
  const std::vector<int> cases = tuned_cases(config);
  std::string scenario_table;
  for (const int c : cases) {
    const BestRecord best =
        read_best_record(layout::case_dir(run_dir, c) / layout::kBest, "summary");
    if (c == layout::kScenarioCase) scenario_table = scenario_summary(config, best);
    const std::vector<double> x = best.point();
    const int underdamped = underdamped_axes(x);
    underdamped_total += underdamped;
    const std::vector<std::string> outside = genes_outside(x, original);
    md += fmt::format(
        "| {} | {:.6g} | {} | {} | {} | {:.1f} | {:.0f} | {} of 6 | {} |\n",
        c == layout::kScenarioCase ? std::string(layout::kScenarioFolder) : std::to_string(c),
        best.ev, best.diverged ? "yes" : "no", best.generations, best.evaluations,
        fmt::join(best.kv, ", "), fmt::join(best.kp, ", "), underdamped,
        outside.empty() ? std::string("none") : fmt::format("{}", fmt::join(outside, ", ")));
    csv += fmt::format("{},{},{},{},{}", c, best.ev, best.diverged ? 1 : 0, best.generations,
                       best.evaluations);
    for (const double v : best.kv) csv += fmt::format(",{}", v);
    for (const double v : best.kp) csv += fmt::format(",{}", v);
    csv += fmt::format(",{},{}\n", underdamped, outside.size());
  }
  md +=
      fmt::format("\nSeed {}, population {}, generations {}, VSS {}. Configuration: config.toml.\n",
                  config.run.seed, config.ga.population, config.ga.generations,
                  config.vss.enabled ? "on" : "off");
  md +=
      fmt::format("Under-damped (Kv_i < 2 sqrt(Kp_i)): {} of the {} best axes; VSS space \"{}\".\n",
                  underdamped_total, 6 * cases.size(), ga::to_string(config.vss.space));
  md += scenario_table;
  core::write_file_atomically(run_dir / layout::kSummaryMarkdown, md);
  core::write_file_atomically(run_dir / layout::kSummaryCsv, csv);
}

}  // namespace vssga::app
