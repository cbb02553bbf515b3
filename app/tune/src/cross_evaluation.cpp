#include "vssga/app/tune/cross_evaluation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/io/toml_schema.hpp"
#include "vssga/app/tune/best_record.hpp"
#include "vssga/app/tune/case_simulator.hpp"
#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/app/tune/scenario_problem.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

using core::InputError;

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out(1, '"');
  for (const char c : text) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

/// Six gains of `key` in a [[gains]] table: one number for every axis, or an array of 6, each
/// finite and > 0.
sim::Vector6 read_six(const toml::table& table, const char* key, const std::string& where) {
  const std::string name = where + "." + key;
  const toml::node* node = table.get(key);
  if (node == nullptr) throw InputError(name, "six gains, or one for every axis", "none");
  sim::Vector6 out;
  const auto number = [&name](const toml::node& n) {
    const std::optional<double> v = n.value<double>();
    if (!v || !std::isfinite(*v) || *v <= 0)
      throw InputError(name, "finite gains > 0",
                       n.is_number() ? fmt::format("{}", n.value_or(0.0)) : toml_type_name(n));
    return *v;
  };
  if (node->is_number()) {
    out.setConstant(number(*node));
    return out;
  }
  const toml::array* array = node->as_array();
  if (array == nullptr || array->size() != 6) {
    throw InputError(name, "one number, or an array of 6 (axes 1-6)",
                     array ? fmt::format("{} items", array->size()) : toml_type_name(*node));
  }
  for (std::size_t i = 0; i < 6; ++i) out[static_cast<int>(i)] = number(*array->get(i));
  return out;
}

}  // namespace

std::vector<NamedGains> read_gain_sets(const std::filesystem::path& file) {
  const std::string text = read_text_file(file.string(), "--gains", kMaxInputFileBytes);
  if (file.extension() == ".json") {
    const BestRecord best = parse_best_record(text, file.string());
    NamedGains g;
    // A run's own best.json is named by its run and case ("run/case1"); a copy under another
    // name ("main_case1.json") by that name, which says more than the folder it was put in.
    const std::filesystem::path case_dir = file.parent_path();
    g.name = file.filename() == layout::kBest
                 ? (case_dir.parent_path().filename() / case_dir.filename()).generic_string()
                 : file.stem().generic_string();
    if (g.name.empty() || g.name == "/") g.name = file.generic_string();
    for (int i = 0; i < 6; ++i) {
      g.gains.kp[i] = best.kp[static_cast<std::size_t>(i)];
      g.gains.kv[i] = best.kv[static_cast<std::size_t>(i)];
    }
    return {g};
  }
  const toml::table table = parse_toml(text, file.string());
  for (const std::string& key : keys_in_file_order(table)) {
    if (key != "gains")
      throw InputError(file.string() + ": " + key, "[[gains]] tables only", "an unknown key");
  }
  const toml::array* list = table["gains"].as_array();
  if (list == nullptr || list->empty() || !list->is_array_of_tables())
    throw InputError(file.string() + ": gains", "one or more [[gains]] tables (name, kp, kv)",
                     list == nullptr ? "none" : "an empty list or not tables");
  std::vector<NamedGains> out;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const toml::table& entry = *list->get(i)->as_table();
    const std::string where = fmt::format("{}: gains[{}]", file.string(), i);
    for (const std::string& key : keys_in_file_order(entry)) {
      if (key != "name" && key != "kp" && key != "kv")
        throw InputError(where + "." + key, "name, kp or kv", "an unknown key");
    }
    NamedGains g;
    g.name = fmt::format("gains{}", i + 1);
    if (const toml::node* name = entry.get("name")) {
      const std::optional<std::string> text = name->value<std::string>();
      if (!text || text->empty())
        throw InputError(where + ".name", "a non-empty string (the row's name in matrix.csv)",
                         text ? "an empty string" : toml_type_name(*name));
      g.name = *text;
    }
    g.gains.kp = read_six(entry, "kp", where);
    g.gains.kv = read_six(entry, "kv", where);
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<Scenario> cross_evaluation_scenarios(const TuneConfig& config) {
  std::vector<Scenario> out = config.scenarios;
  out.insert(out.end(), config.validation.begin(), config.validation.end());
  if (out.empty()) {
    for (const int c : config.run.cases) {
      Scenario s;
      s.settings.insert("case", static_cast<std::int64_t>(c));
      out.push_back(std::move(s));
    }
  }
  return out;
}

double CrossEvaluation::relative(std::size_t row, std::size_t column) const {
  const std::size_t n = columns.size();
  if (diverged[row * n + column]) return std::numeric_limits<double>::quiet_NaN();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (!diverged[r * n + column]) best = std::min(best, ev[r * n + column]);
  }
  return ev[row * n + column] / best;
}

CrossEvaluation cross_evaluate(const TuneConfig& config, const std::vector<NamedGains>& gains,
                               std::size_t threads, int lanes, StopToken stop) {
  const std::vector<Scenario> scenarios = cross_evaluation_scenarios(config);
  CrossEvaluation out;
  for (const NamedGains& g : gains) out.rows.push_back(g.name);
  for (const Scenario& s : scenarios) out.columns.push_back(scenario_label(s));
  std::vector<double> points;
  for (const NamedGains& g : gains) {
    for (int i = 0; i < 6; ++i) points.push_back(g.gains.kv[i]);
    for (int i = 0; i < 6; ++i) points.push_back(g.gains.kp[i]);
  }
  const auto simulators = make_scenario_simulators(config, scenarios, tuning_robot(config));
  std::vector<core::EvaluationResult> column(gains.size());
  std::vector<std::vector<core::EvaluationResult>> by_column;
  for (const auto& simulator : simulators) {
    if (stop.stop_requested()) return {out.rows, out.columns, {}, {}};
    const GainTuningProblem problem(simulator, lanes);
    // Contained as a tuning run's evaluations are: a cell whose simulation throws or gives a
    // non-finite Ev is the penalty, marked diverged, instead of ending the matrix.
    const core::ContainedProblem contained(problem, config.simulation.penalty);
    core::BatchEvaluator evaluator(contained,
                                   threads == 0 ? core::default_thread_count() : threads);
    evaluator.evaluate(points, column);
    by_column.push_back(column);
  }
  for (std::size_t r = 0; r < gains.size(); ++r) {
    for (std::size_t c = 0; c < simulators.size(); ++c) {
      out.ev.push_back(by_column[c][r].cost);
      out.diverged.push_back(by_column[c][r].penalized);
    }
  }
  return out;
}

void write_cross_evaluation(const std::filesystem::path& dir, const CrossEvaluation& result,
                            const PlotOptions& plot_options) {
  const std::size_t n = result.columns.size();
  std::string header = "gains";
  for (const std::string& c : result.columns) {
    header.push_back(',');
    header += csv_field(c);
  }
  std::string matrix = header + ",worst_Ev\n", relative = header + ",worst_relative\n";
  std::string grid;
  for (std::size_t r = 0; r < result.rows.size(); ++r) {
    matrix += csv_field(result.rows[r]);
    relative += csv_field(result.rows[r]);
    double worst = 0, worst_relative = 0;
    for (std::size_t c = 0; c < n; ++c) {
      const double ev = result.ev[r * n + c];
      const double rel = result.relative(r, c);
      worst = std::max(worst, ev);
      worst_relative = std::isnan(rel) ? rel : std::max(worst_relative, rel);
      matrix += fmt::format(",{}", ev);
      relative += std::isnan(rel) ? std::string(",diverged") : fmt::format(",{}", rel);
      grid += fmt::format("{} {} {}\n", c, r,
                          std::isnan(rel) ? std::string("NaN") : fmt::format("{}", rel));
    }
    matrix += fmt::format(",{}\n", worst);
    relative += std::isnan(worst_relative) ? std::string(",diverged\n")
                                           : fmt::format(",{}\n", worst_relative);
    grid += '\n';
  }
  core::write_file_atomically(dir / "matrix.csv", matrix);
  core::write_file_atomically(dir / "relative.csv", relative);
  if (result.ev.empty()) return;
  core::write_file_atomically(dir / "cross_eval_grid.dat", grid);
  std::string xtics, ytics;
  for (std::size_t c = 0; c < n; ++c)
    xtics += fmt::format("{}{} {}", c == 0 ? "" : ", ", gnuplot_text(result.columns[c]), c);
  for (std::size_t r = 0; r < result.rows.size(); ++r)
    ytics += fmt::format("{}{} {}", r == 0 ? "" : ", ", gnuplot_text(result.rows[r]), r);
  const std::string commands = fmt::format(
      "set title {}\nset xlabel 'scenario'\nset ylabel 'gain set'\n"
      "set cblabel 'Ev / the column''s best'\nset datafile missing 'NaN'\n"
      "set xtics ({}) {}\nset ytics ({})\nset bmargin {}\n"
      "set xrange [-0.5:{}]\nset yrange [{}:-0.5]\nset palette rgbformulae 33,13,10\n"
      "plot {} using 1:2:3 with image notitle",
      gnuplot_text("cross-evaluation: Ev relative to each scenario's best gain set (blank: "
                   "diverged)"),
      // Up to a dozen scenario names fit at 45 degrees; more (36 in the study) stand upright
      // in a smaller font, so that neighbours do not overwrite each other.
      xtics, n > 12 ? "rotate by 90 right font ',7'" : "rotate by 45 right", ytics, n > 12 ? 12 : 8,
      static_cast<double>(n) - 0.5, static_cast<double>(result.rows.size()) - 0.5,
      gnuplot_file("cross_eval_grid.dat"));
  (void)render_plot(dir, "cross_eval", commands, plot_options);
}

}  // namespace vssga::app
