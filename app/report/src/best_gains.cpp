#include "vssga/app/report/best_gains.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/io/toml_schema.hpp"
#include "vssga/app/report/quantiles.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {

GainBounds parse_gain_bounds(const std::string& config_text, const std::string& source) {
  using core::InputError;
  const toml::table file = parse_toml(config_text, source);
  GainBounds b;
  const toml::node* section = file.get("gains");
  if (section == nullptr) return b;
  const toml::table* gains = section->as_table();
  if (gains == nullptr) throw InputError(source + ": gains", "a table", toml_type_name(*section));
  const auto read = [&](const char* key, double& field) {
    const toml::node* node = gains->get(key);
    if (node == nullptr) return;
    const std::string name = fmt::format("{}: gains.{}", source, key);
    if (!node->is_number()) throw InputError(name, "a finite gain > 0", toml_type_name(*node));
    field = node->value<double>().value_or(0.0);
    if (!(std::isfinite(field) && field > 0))
      throw InputError(name, "a finite gain > 0", fmt::format("{}", field));
  };
  read("kv_min", b.kv_min);
  read("kv_max", b.kv_max);
  read("kp_min", b.kp_min);
  read("kp_max", b.kp_max);
  if (!(b.kv_max > b.kv_min))
    throw InputError(source + ": gains.kv_max", fmt::format("a gain > kv_min = {}", b.kv_min),
                     fmt::format("{}", b.kv_max));
  if (!(b.kp_max > b.kp_min))
    throw InputError(source + ": gains.kp_max", fmt::format("a gain > kp_min = {}", b.kp_min),
                     fmt::format("{}", b.kp_max));
  return b;
}

GainBounds read_gain_bounds(const std::filesystem::path& run_dir) {
  const std::filesystem::path path = run_dir / layout::kConfig;
  return parse_gain_bounds(read_text_file(path.string(), "DIR", kMaxInputFileBytes), path.string());
}

int underdamped_axes(const RunGains& run) {
  int n = 0;
  for (std::size_t i = 0; i < 6; ++i) n += run.kv[i] < 2.0 * std::sqrt(run.kp[i]);
  return n;
}

bool outside_original_space(const RunGains& run) {
  const GainBounds& b = run.bounds;
  for (std::size_t i = 0; i < 6; ++i) {
    if (!(b.kv_min <= run.kv[i] && run.kv[i] <= b.kv_max)) return true;
    if (!(b.kp_min <= run.kp[i] && run.kp[i] <= b.kp_max)) return true;
  }
  return false;
}

BestGainsSummary summarise_best_gains(const std::vector<RunGains>& runs) {
  BestGainsSummary s;
  s.runs = runs.size();
  std::vector<double> max_kp_ratio_of_run;
  for (const RunGains& r : runs) {
    const int underdamped = underdamped_axes(r);
    s.underdamped_axes += static_cast<std::size_t>(underdamped);
    s.runs_underdamped += underdamped > 0;
    s.runs_outside += outside_original_space(r);
    double kp_ratio = 0;
    for (std::size_t i = 0; i < 6; ++i) {
      s.max_kv_ratio = std::max(s.max_kv_ratio, r.kv[i] / r.bounds.kv_max);
      kp_ratio = std::max(kp_ratio, r.kp[i] / r.bounds.kp_max);
    }
    s.max_kp_ratio = std::max(s.max_kp_ratio, kp_ratio);
    max_kp_ratio_of_run.push_back(kp_ratio);
  }
  if (!max_kp_ratio_of_run.empty()) s.median_max_kp_ratio = quantile(max_kp_ratio_of_run, 0.5);
  return s;
}

}  // namespace vssga::app
