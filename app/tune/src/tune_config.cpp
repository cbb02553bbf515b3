#include "vssga/app/tune/tune_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include "vssga/app/io/fnv1a.hpp"
#include "vssga/app/io/run_layout.hpp"
#include "vssga/app/io/toml_schema.hpp"
#include "vssga/app/tune/algorithm_choice.hpp"
#include "vssga/app/tune/case_simulator.hpp"
#include "vssga/app/tune/simulation_setup.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/inverse_kinematics.hpp"

namespace vssga::app {
namespace {

using core::InputError;

/// One TOML key bound to a field: how to read it and how to print it.
struct Field {
  std::string section, key;
  std::function<void(const toml::node&, const std::string&)> read;
  std::function<std::string()> write;
  /// The value as a TOML node (to_toml_table).
  std::function<void(toml::table&)> put;
  /// For a key written only when set (the servo loop's): whether it was. Empty: always written.
  std::function<bool()> is_set = {};
};

double read_double(const toml::node& node, const std::string& name) {
  if (const auto v = node.as_floating_point()) return v->get();
  if (const auto v = node.as_integer()) return static_cast<double>(v->get());
  throw InputError(name, "a number", toml_type_name(node));
}

std::int64_t read_integer(const toml::node& node, const std::string& name) {
  if (const auto v = node.as_integer()) return v->get();
  throw InputError(name, "an integer", toml_type_name(node));
}

/// A string as a TOML basic string, quotes and escapes included.
std::string toml_quoted(const std::string& text) {
  std::ostringstream out;
  out << toml::value<std::string>(text);
  return out.str();
}

/// A value as TOML writes it (for messages).
std::string toml_value_text(const toml::node& node) {
  std::ostringstream out;
  node.visit([&out](const auto& v) { out << v; });
  return out.str();
}

std::string number_text(double value) {
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // keep it a TOML float
  return text;
}

/// Sets table[section][key] = value, creating the section.
template <typename T>
void put(toml::table& table, const std::string& section, const std::string& key, T value) {
  if (!table.contains(section)) table.insert(section, toml::table{});
  table[section].as_table()->insert_or_assign(key, std::move(value));
}

/// to_word of an enum of the configuration, as a string (add_word's printer).
template <typename Enum>
std::string word_of(const Enum& value) {
  return to_word(value);
}

std::string vss_space_word(const ga::NarrowingMode& mode) {
  return std::string(ga::to_string(mode));
}

sim::ArmConfiguration parse_arm_code(const std::string& code, const std::string& field) {
  return sim::parse_arm_configuration(code, field);
}

std::string arm_code(const sim::ArmConfiguration& configuration) {
  return sim::to_string(configuration);
}

/// Six per-joint numbers: an array of 6, or one number for every joint.
std::array<double, 6> read_per_joint(const toml::node& n, const std::string& name) {
  std::array<double, 6> values{};
  if (n.is_number()) {
    values.fill(read_double(n, name));
    return values;
  }
  const auto* array = n.as_array();
  if (!array || array->size() != 6) {
    throw InputError(name, "one number, or an array of 6 (joints 1-6)",
                     array ? fmt::format("{} items", array->size()) : toml_type_name(n));
  }
  for (std::size_t i = 0; i < 6; ++i) values[i] = read_double(*array->get(i), name);
  return values;
}

std::string per_joint_text(const std::array<double, 6>& values) {
  return fmt::format("[{}, {}, {}, {}, {}, {}]", number_text(values[0]), number_text(values[1]),
                     number_text(values[2]), number_text(values[3]), number_text(values[4]),
                     number_text(values[5]));
}

toml::array per_joint_array(const std::array<double, 6>& values) {
  toml::array array;
  for (const double v : values) array.push_back(v);
  return array;
}

bool unlimited(const std::array<double, 6>& limits) {
  return std::all_of(limits.begin(), limits.end(),
                     [](double l) { return l == sim::ServoLoopConfig::kNoLimit; });
}

/// The servo loop's keys of [simulation], each written only when set; to_toml_table puts the
/// effective value (the plant's where the key is not set), so that sweep columns have one.
void add_servo_fields(ServoSettings& servo, std::vector<Field>& out) {
  const auto effective = [&servo] { return servo.loop(); };
  out.push_back({"simulation", "plant",
                 [&servo](const toml::node& n, const std::string& name) {
                   const auto v = n.as_string();
                   if (!v) throw InputError(name, "a string", toml_type_name(n));
                   servo.plant = parse_plant(v->get(), name);
                 },
                 [&servo] { return fmt::format("\"{}\"", to_word(servo.plant)); },
                 [&servo](toml::table& t) {
                   put(t, "simulation", "plant", std::string(to_word(servo.plant)));
                 },
                 [&servo] { return servo.plant != sim::ServoPlant::Ideal; }});
  const auto add_per_joint = [&](const char* key, std::optional<std::array<double, 6>>& field,
                                 auto effective_value, bool empty_is_unlimited) {
    out.push_back({"simulation", key,
                   [&field, empty_is_unlimited](const toml::node& n, const std::string& name) {
                     const auto* array = n.as_array();
                     if (empty_is_unlimited && array && array->empty()) {
                       field = std::array<double, 6>{};
                       field->fill(sim::ServoLoopConfig::kNoLimit);
                       return;
                     }
                     field = read_per_joint(n, name);
                   },
                   [&field, empty_is_unlimited] {
                     return empty_is_unlimited && unlimited(*field) ? std::string("[]")
                                                                    : per_joint_text(*field);
                   },
                   [key, effective_value, empty_is_unlimited](toml::table& t) {
                     const std::array<double, 6> v = effective_value();
                     put(t, "simulation", key,
                         empty_is_unlimited && unlimited(v) ? toml::array{} : per_joint_array(v));
                   },
                   [&field] { return field.has_value(); }});
  };
  add_per_joint(
      "counts_per_rad", servo.counts_per_rad, [effective] { return effective().counts_per_rad; },
      false);
  out.push_back({"simulation", "velocity_estimate",
                 [&servo](const toml::node& n, const std::string& name) {
                   const auto v = n.as_string();
                   if (!v) throw InputError(name, "a string", toml_type_name(n));
                   servo.velocity_estimate = parse_velocity_estimate(v->get(), name);
                 },
                 [&servo] { return fmt::format("\"{}\"", to_word(*servo.velocity_estimate)); },
                 [effective](toml::table& t) {
                   put(t, "simulation", "velocity_estimate",
                       std::string(to_word(effective().velocity_estimate)));
                 },
                 [&servo] { return servo.velocity_estimate.has_value(); }});
  out.push_back({"simulation", "velocity_cutoff_hz",
                 [&servo](const toml::node& n, const std::string& name) {
                   servo.velocity_cutoff_hz = read_double(n, name);
                 },
                 [&servo] { return number_text(*servo.velocity_cutoff_hz); },
                 [effective](toml::table& t) {
                   put(t, "simulation", "velocity_cutoff_hz", effective().velocity_cutoff_hz);
                 },
                 [&servo] { return servo.velocity_cutoff_hz.has_value(); }});
  add_per_joint(
      "noise_sigma_rad", servo.noise_sigma_rad, [effective] { return effective().noise_sigma_rad; },
      false);
  const auto add_integer_setting = [&](const char* key, std::optional<std::int64_t>& field,
                                       auto effective_value) {
    out.push_back(
        {"simulation", key,
         [&field](const toml::node& n, const std::string& name) { field = read_integer(n, name); },
         [&field] { return std::to_string(*field); },
         [key, effective_value](toml::table& t) { put(t, "simulation", key, effective_value()); },
         [&field] { return field.has_value(); }});
  };
  add_integer_setting("noise_seed", servo.noise_seed,
                      [effective] { return static_cast<std::int64_t>(effective().noise_seed); });
  add_integer_setting("delay_periods", servo.delay_periods,
                      [effective] { return static_cast<std::int64_t>(effective().delay_periods); });
  add_per_joint(
      "torque_limit_nm", servo.torque_limit_nm, [effective] { return effective().torque_limit_nm; },
      true);
}

std::vector<Field> fields(TuneConfig& c) {
  std::vector<Field> out;
  const auto add_double = [&](const char* section, const char* key, double& field) {
    out.push_back(
        {section, key,
         [&field](const toml::node& n, const std::string& name) { field = read_double(n, name); },
         [&field] { return number_text(field); },
         [section, key, &field](toml::table& t) { put(t, section, key, field); }});
  };
  const auto add_integer = [&](const char* section, const char* key, std::int64_t& field) {
    out.push_back(
        {section, key,
         [&field](const toml::node& n, const std::string& name) { field = read_integer(n, name); },
         [&field] { return std::to_string(field); },
         [section, key, &field](toml::table& t) { put(t, section, key, field); }});
  };
  const auto add_bool = [&](const char* section, const char* key, bool& field) {
    out.push_back({section, key,
                   [&field](const toml::node& n, const std::string& name) {
                     const auto v = n.as_boolean();
                     if (!v) throw InputError(name, "true or false", toml_type_name(n));
                     field = v->get();
                   },
                   [&field] { return std::string(field ? "true" : "false"); },
                   [section, key, &field](toml::table& t) { put(t, section, key, field); }});
  };
  const auto add_string = [&](const char* section, const char* key, std::string& field) {
    out.push_back({section, key,
                   [&field](const toml::node& n, const std::string& name) {
                     const auto v = n.as_string();
                     if (!v) throw InputError(name, "a string", toml_type_name(n));
                     field = v->get();
                   },
                   [&field] { return fmt::format("\"{}\"", field); },
                   [section, key, &field](toml::table& t) { put(t, section, key, field); }});
  };
  // A word of the TOML as its enum: read as a string, then parsed (the error names the key).
  const auto add_word = [&]<typename T>(const char* section, const char* key, T& field,
                                        T (*parse)(const std::string&, const std::string&),
                                        std::string (*word)(const T&)) {
    out.push_back(
        {section, key,
         [&field, parse](const toml::node& n, const std::string& name) {
           const auto v = n.as_string();
           if (!v) throw InputError(name, "a string", toml_type_name(n));
           field = parse(v->get(), name);
         },
         [&field, word] { return fmt::format("\"{}\"", word(field)); },
         [section, key, &field, word](toml::table& t) { put(t, section, key, word(field)); }});
  };
  const auto add_point = [&](const char* section, const char* key, std::array<double, 3>& field) {
    out.push_back({section, key,
                   [&field](const toml::node& n, const std::string& name) {
                     const auto* array = n.as_array();
                     if (!array || array->size() != 3) {
                       throw InputError(
                           name, "an array of 3 numbers (x, y, z) [m]",
                           array ? fmt::format("{} items", array->size()) : toml_type_name(n));
                     }
                     for (std::size_t i = 0; i < 3; ++i)
                       field[i] = read_double(*array->get(i), name);
                   },
                   [&field] {
                     return fmt::format("[{}, {}, {}]", number_text(field[0]),
                                        number_text(field[1]), number_text(field[2]));
                   },
                   [section, key, &field](toml::table& t) {
                     put(t, section, key, toml::array{field[0], field[1], field[2]});
                   }});
  };
  const auto add_limits = [&](const char* section, const char* key, std::array<double, 2>& field) {
    out.push_back(
        {section, key,
         [&field](const toml::node& n, const std::string& name) {
           const auto* array = n.as_array();
           if (!array || array->size() != 2) {
             throw InputError(name, "an array of 2 numbers [min, max]",
                              array ? fmt::format("{} items", array->size()) : toml_type_name(n));
           }
           for (std::size_t i = 0; i < 2; ++i) field[i] = read_double(*array->get(i), name);
         },
         [&field] { return fmt::format("[{}, {}]", number_text(field[0]), number_text(field[1])); },
         [section, key, &field](toml::table& t) {
           put(t, section, key, toml::array{field[0], field[1]});
         }});
  };
  out.push_back({"run", "cases",
                 [&c](const toml::node& n, const std::string& name) {
                   const auto* array = n.as_array();
                   if (!array)
                     throw InputError(name, "an array of case numbers", toml_type_name(n));
                   c.run.cases.clear();
                   for (const toml::node& item : *array) {
                     // Range-check before narrowing: 4294967297 must not become case 1.
                     const std::int64_t v = read_integer(item, name);
                     if (v < 1 || v > 4) {
                       throw InputError(name, "case numbers 1, 2, 3 or 4", std::to_string(v));
                     }
                     c.run.cases.push_back(static_cast<int>(v));
                   }
                 },
                 [&c] { return fmt::format("[{}]", fmt::join(c.run.cases, ", ")); },
                 [&c](toml::table& t) {
                   toml::array cases;
                   for (const int k : tuned_cases(c)) cases.push_back(k);
                   put(t, "run", "cases", std::move(cases));
                 },
                 // A run over scenarios has no cases of its own (the scenarios name theirs).
                 [&c] { return c.scenarios.empty(); }});
  out.push_back(
      {"run", "seed",
       [&c](const toml::node& n, const std::string& name) {
         const std::int64_t v = read_integer(n, name);
         if (v < 0) throw InputError(name, "a seed >= 0", std::to_string(v));
         c.run.seed = static_cast<std::uint64_t>(v);
       },
       [&c] { return std::to_string(c.run.seed); },
       [&c](toml::table& t) { put(t, "run", "seed", static_cast<std::int64_t>(c.run.seed)); }});
  // Written only in a run over scenarios: a configuration without them keeps its text.
  out.push_back(
      {"run", "objective",
       [&c](const toml::node& n, const std::string& name) {
         const auto v = n.as_string();
         if (!v) throw InputError(name, "a string", toml_type_name(n));
         c.run.objective = parse_objective(v->get(), name);
       },
       [&c] { return fmt::format("\"{}\"", to_word(c.run.objective)); },
       [&c](toml::table& t) { put(t, "run", "objective", std::string(to_word(c.run.objective))); },
       [&c] { return !c.scenarios.empty(); }});
  out.push_back({"run", "quantile",
                 [&c](const toml::node& n, const std::string& name) {
                   c.run.quantile = read_double(n, name);
                 },
                 [&c] { return number_text(c.run.quantile); },
                 [&c](toml::table& t) { put(t, "run", "quantile", c.run.quantile); },
                 [&c] { return !c.scenarios.empty() && c.run.objective == Objective::Quantile; }});
  add_integer("ga", "population", c.ga.population);
  add_integer("ga", "generations", c.ga.generations);
  add_integer("ga", "elites", c.ga.elites);
  add_integer("ga", "tournament_size", c.ga.tournament_size);
  add_double("ga", "crossover_probability", c.ga.crossover_probability);
  add_double("ga", "swap_probability", c.ga.swap_probability);
  add_double("ga", "mutation_probability", c.ga.mutation_probability);
  add_string("ga", "algorithm", c.ga.algorithm);
  add_double("gains", "kv_min", c.gains.kv_min);
  add_double("gains", "kv_max", c.gains.kv_max);
  add_double("gains", "kp_min", c.gains.kp_min);
  add_double("gains", "kp_max", c.gains.kp_max);
  add_integer("gains", "kv_bits", c.gains.kv_bits);
  add_integer("gains", "kp_bits", c.gains.kp_bits);
  add_double("gains", "manual_kv", c.gains.manual_kv);
  add_double("gains", "manual_kp", c.gains.manual_kp);
  add_double("gains", "initial_kv_half_width", c.gains.initial_kv_half_width);
  add_double("gains", "initial_kp_half_width", c.gains.initial_kp_half_width);
  add_bool("vss", "enabled", c.vss.enabled);
  add_integer("vss", "window_generations", c.vss.window_generations);
  add_integer("vss", "narrowed_generations", c.vss.narrowed_generations);
  add_double("vss", "kv_half_width", c.vss.kv_half_width);
  add_double("vss", "kp_half_width", c.vss.kp_half_width);
  add_double("vss", "relative_tolerance", c.vss.relative_tolerance);
  add_word("vss", "space", c.vss.space, &parse_vss_space, &vss_space_word);
  add_limits("vss", "kp_limits", c.vss.kp_limits);
  add_limits("vss", "kv_limits", c.vss.kv_limits);
  add_double("simulation", "servo_period_s", c.simulation.servo_period_s);
  add_integer("simulation", "substeps", c.simulation.substeps);
  add_word("simulation", "integrator", c.simulation.integrator, &parse_integrator,
           &word_of<sim::Integrator>);
  add_word("simulation", "friction", c.simulation.friction, &parse_friction,
           &word_of<sim::FrictionMode>);
  add_word("simulation", "error", c.simulation.error, &parse_error_measure,
           &word_of<sim::ErrorMeasure>);
  add_double("simulation", "divergence_bound_m", c.simulation.divergence_bound_m);
  add_double("simulation", "max_condition_number", c.simulation.max_condition_number);
  add_double("simulation", "penalty", c.simulation.penalty);
  add_bool("simulation", "enforce_joint_limits", c.simulation.enforce_joint_limits);
  add_word("simulation", "initial_configuration", c.simulation.initial_configuration,
           &parse_arm_code, &arm_code);
  add_servo_fields(c.simulation.servo, out);
  out.push_back({"simulation", "plant_payload_kg",
                 [&c](const toml::node& n, const std::string& name) {
                   c.simulation.plant_payload_kg = read_double(n, name);
                 },
                 [&c] { return number_text(*c.simulation.plant_payload_kg); },
                 [&c](toml::table& t) {
                   put(t, "simulation", "plant_payload_kg",
                       c.simulation.plant_payload_kg.value_or(0.0));
                 },
                 [&c] { return c.simulation.plant_payload_kg.has_value(); }});
  add_integer("simulation", "lanes", c.simulation.lanes);
  add_point("trajectory", "start_m", c.trajectory.start_m);
  add_point("trajectory", "end_m", c.trajectory.end_m);
  add_double("trajectory", "total_time_s", c.trajectory.total_time_s);
  add_double("trajectory", "ramp_time_s", c.trajectory.ramp_time_s);
  add_double("trajectory", "sample_period_s", c.trajectory.sample_period_s);
  add_double("trajectory", "amplitude_m", c.trajectory.amplitude_m);
  add_word("trajectory", "phase_reference", c.trajectory.phase_reference, &parse_phase_reference,
           &word_of<sim::PhaseReference>);
  add_double("model_error", "mass_scale", c.model_error.mass_scale);
  add_double("model_error", "inertia_scale", c.model_error.inertia_scale);
  add_double("model_error", "payload_kg", c.model_error.payload_kg);
  return out;
}

void require(bool ok, const std::string& field, const std::string& expected,
             const std::string& found) {
  if (!ok) throw InputError(field, expected, found);
}

/// Whether `f` is a key a scenario may set: the path, the model error, the plant's friction and
/// its servo loop, i.e. what differs between the motions, payloads and arms one gain set must
/// serve; the GA, the gains and the simulation's numerics stay the run's.
bool is_scenario_field(const Field& f) {
  if (f.section == "trajectory" || f.section == "model_error") return true;
  if (f.section != "simulation") return false;
  return f.key == "friction" || f.key == "plant" || f.key == "plant_payload_kg" ||
         f.key == "counts_per_rad" || f.key == "velocity_estimate" ||
         f.key == "velocity_cutoff_hz" || f.key == "noise_sigma_rad" || f.key == "noise_seed" ||
         f.key == "delay_periods" || f.key == "torque_limit_nm";
}

/// The field a scenario key sets in `fields`, or nullptr ("case", "name", "weight" are not
/// fields of a section).
Field* scenario_field(std::vector<Field>& fields, const std::string& key) {
  for (Field& f : fields) {
    if (f.key == key && is_scenario_field(f)) return &f;
  }
  return nullptr;
}

int scenario_case_of(const Scenario& scenario, const TuneConfig& base) {
  if (const auto c = scenario.settings["case"].value<std::int64_t>()) return static_cast<int>(*c);
  return base.run.cases.empty() ? 1 : base.run.cases.front();
}

/// The text of `[[key]]` tables for to_toml: name and weight, then the settings in
/// scenario_keys() order, each value as its field writes it.
std::string scenario_list_text(const std::vector<Scenario>& list, const std::string& key) {
  std::string out;
  for (const Scenario& s : list) {
    out += fmt::format("\n[[{}]]\n", key);
    if (!s.name.empty()) out += fmt::format("name = {}\n", toml_quoted(s.name));
    if (s.weight) out += fmt::format("weight = {}\n", number_text(*s.weight));
    for (const std::string& k : scenario_keys()) {
      const toml::node* value = s.settings.get(k);
      if (value == nullptr) continue;
      if (k == "case") {
        out += fmt::format("case = {}\n", value->value_or<std::int64_t>(0));
        continue;
      }
      TuneConfig scratch;
      std::vector<Field> known = fields(scratch);
      Field& f = *scenario_field(known, k);
      f.read(*value, k);
      out += fmt::format("{} = {}\n", k, f.write());
    }
  }
  return out;
}

/// An error of scenario `index`'s configuration, named as the user wrote it: a setting of the
/// scenario as "scenarios[2].payload_kg", anything else with "scenarios[2]" in front.
InputError scenario_error(const InputError& e, const Scenario& scenario, const std::string& where) {
  const std::string& field = e.field();
  const auto dot = field.find('.');
  const std::string key = dot == std::string::npos ? field : field.substr(dot + 1);
  const std::string message = e.what();
  if (scenario.settings.contains(key) && message.rfind(field, 0) == 0) {
    return InputError(where + "." + key + message.substr(field.size()));
  }
  return e.with_context(where);
}

}  // namespace

const char* to_word(Objective objective) {
  switch (objective) {
    case Objective::Mean:
      return "mean";
    case Objective::Max:
      return "max";
    case Objective::Quantile:
      return "quantile";
  }
  return "?";
}

Objective parse_objective(const std::string& text, const std::string& field) {
  if (text == "mean") return Objective::Mean;
  if (text == "max") return Objective::Max;
  if (text == "quantile") return Objective::Quantile;
  throw InputError(field, "mean, max or quantile", fmt::format("\"{}\"", text));
}

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> keys = [] {
    TuneConfig defaults;
    std::vector<std::string> out{"case"};
    for (const Field& f : fields(defaults)) {
      if (is_scenario_field(f)) out.push_back(f.key);
    }
    return out;
  }();
  return keys;
}

std::vector<Scenario> parse_scenario_list(const toml::node& node, const std::string& key) {
  const toml::array* array = node.as_array();
  if (array == nullptr || !array->is_array_of_tables() || array->empty()) {
    throw InputError(key, fmt::format("at least one [[{}]] table", key),
                     array == nullptr ? toml_type_name(node)
                     : array->empty() ? std::string("an empty list")
                                      : std::string("an array of non-tables"));
  }
  std::vector<std::string> known{"name", "weight"};
  known.insert(known.end(), scenario_keys().begin(), scenario_keys().end());
  std::vector<Scenario> out;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::table& table = *array->get(i)->as_table();
    const std::string where = fmt::format("{}[{}]", key, i);
    Scenario scenario;
    for (const std::string& k : keys_in_file_order(table)) {
      const toml::node& value = *table.get(k);
      const std::string name = where + "." + k;
      if (k == "name") {
        const auto v = value.as_string();
        if (!v) throw InputError(name, "a string", toml_type_name(value));
        scenario.name = v->get();
      } else if (k == "weight") {
        scenario.weight = read_double(value, name);
      } else if (k == "case") {
        const std::int64_t c = read_integer(value, name);
        if (c < 1 || c > 4) throw InputError(name, "case 1, 2, 3 or 4", std::to_string(c));
        scenario.settings.insert_or_assign(k, c);
      } else {
        TuneConfig scratch;
        std::vector<Field> all = fields(scratch);
        Field* f = scenario_field(all, k);
        if (f == nullptr) {
          throw InputError(name,
                           fmt::format("a scenario key (did you mean {}?)", nearest_name(k, known)),
                           "an unknown key");
        }
        f->read(value, name);  // its type, named as the user wrote it
        // Kept as the field writes it (1 as 1.0, one count for six joints as six), so that
        // the text read back from config.toml holds the same settings.
        toml::table canonical;
        f->put(canonical);
        canonical[f->section][f->key].node()->visit(
            [&](const auto& v) { scenario.settings.insert_or_assign(k, v); });
      }
    }
    out.push_back(std::move(scenario));
  }
  return out;
}

TuneConfig scenario_config(const TuneConfig& base, const Scenario& scenario) {
  TuneConfig config = base;
  config.scenarios.clear();
  config.validation.clear();
  config.run.cases = {scenario_case_of(scenario, base)};
  config.run.objective = Objective::Mean;  // one scenario: nothing to aggregate
  std::vector<Field> known = fields(config);
  for (const std::string& k : scenario_keys()) {
    const toml::node* value = scenario.settings.get(k);
    if (value == nullptr || k == "case") continue;
    scenario_field(known, k)->read(*value, "scenario." + k);
  }
  return config;
}

std::string scenario_label(const Scenario& scenario) {
  if (!scenario.name.empty()) return scenario.name;
  std::string label;
  for (const std::string& k : scenario_keys()) {
    const toml::node* value = scenario.settings.get(k);
    if (value == nullptr) continue;
    const auto text_of = [](const toml::node& n) {
      if (const auto v = n.as_integer()) return std::to_string(v->get());
      if (const auto v = n.as_floating_point()) return fmt::format("{}", v->get());
      if (const auto v = n.as_string()) return "_" + v->get();
      return std::string();
    };
    std::string text = text_of(*value);
    if (const toml::array* a = value->as_array()) {
      // Six equal values as the one; different ones (or none: no torque limit) as a word.
      const bool equal = !a->empty() && std::all_of(a->begin(), a->end(), [&](const auto& n) {
        return text_of(n) == text_of(*a->get(0));
      });
      text = equal ? text_of(*a->get(0)) : a->empty() ? "_none" : "_per_joint";
    }
    label += (label.empty() ? "" : "-") + k + text;
  }
  return label.empty() ? "base" : label;
}

std::vector<int> tuned_cases(const TuneConfig& config) {
  if (!config.scenarios.empty()) return {layout::kScenarioCase};
  return config.run.cases;
}

void TuneConfig::validate() const {
  if (const std::optional<double>& payload = simulation.plant_payload_kg) {
    require(std::isfinite(*payload) && *payload >= 0 &&
                *payload <= SimulationSettings::kMaxPlantPayloadKg,
            "simulation.plant_payload_kg",
            fmt::format("a load in [0, {}] kg", SimulationSettings::kMaxPlantPayloadKg),
            core::format_number(*payload));
  }
  if (!scenarios.empty()) {
    require(run.cases == RunSettings{}.cases, "run.cases",
            "no run.cases with [[scenarios]] (each scenario names its case)",
            fmt::format("run.cases = [{}] and {} scenarios", fmt::join(run.cases, ", "),
                        scenarios.size()));
  } else {
    require(validation.empty(), "validation",
            "[[validation]] only with [[scenarios]] (a run over scenarios)",
            fmt::format("{} validation scenarios and no [[scenarios]]", validation.size()));
    require(run.objective == Objective::Mean, "run.objective",
            "\"mean\" without [[scenarios]] (nothing to aggregate)",
            fmt::format("\"{}\"", to_word(run.objective)));
  }
  if (run.objective == Objective::Quantile) {
    require(run.quantile > 0 && run.quantile <= 1, "run.quantile", "a level in (0, 1]",
            core::format_number(run.quantile));
  }
  // A scenario listed twice would count twice in the aggregate (weight says that openly) or
  // validate on what was tuned; a label twice could not be told apart in summary.md, the
  // convergence plot's key or cross-eval's columns. Both lists together, in order.
  struct Seen {
    std::string where;
    const toml::table* settings;
    std::string label;
  };
  std::vector<Seen> seen;
  for (const auto* list : {&scenarios, &validation}) {
    const std::string key = list == &scenarios ? "scenarios" : "validation";
    for (std::size_t i = 0; i < list->size(); ++i) {
      const Seen here{fmt::format("{}[{}]", key, i), &(*list)[i].settings,
                      scenario_label((*list)[i])};
      for (const Seen& other : seen) {
        require(!(*here.settings == *other.settings), here.where,
                "a scenario whose settings differ from every other's (to count one twice: "
                "weight = 2)",
                fmt::format("the settings of {}", other.where));
        require(here.label != other.label, here.where,
                "a label unlike every other scenario's (set name)",
                fmt::format("\"{}\", the label of {}", here.label, other.where));
      }
      seen.push_back(here);
    }
  }
  for (const auto* list : {&scenarios, &validation}) {
    const std::string key = list == &scenarios ? "scenarios" : "validation";
    double total = 0;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::optional<double>& w = (*list)[i].weight;
      if (!w) {
        total += 1;
        continue;
      }
      const std::string field = fmt::format("{}[{}].weight", key, i);
      require(
          run.objective == Objective::Mean, field, "a weight only under run.objective = \"mean\"",
          fmt::format("weight {} under \"{}\"", core::format_number(*w), to_word(run.objective)));
      require(std::isfinite(*w) && *w >= 0, field, "a finite weight >= 0", core::format_number(*w));
      total += *w;
    }
    require(list->empty() || total > 0, key + ".weight", "weights summing to a number > 0",
            core::format_number(total));
  }
  require(!run.cases.empty(), "run.cases", "at least one case", "an empty list");
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    const int c = run.cases[i];
    require(c >= 1 && c <= 4, "run.cases", "case numbers 1, 2, 3 or 4", std::to_string(c));
    require(std::find(run.cases.begin(), run.cases.begin() + static_cast<std::ptrdiff_t>(i), c) ==
                run.cases.begin() + static_cast<std::ptrdiff_t>(i),
            "run.cases", "distinct case numbers", fmt::format("case {} twice", c));
  }
  // The configuration is stored as TOML, whose integers are signed 64-bit.
  require(run.seed <= static_cast<std::uint64_t>(INT64_MAX), "run.seed",
          fmt::format("a seed in 0..{}", INT64_MAX), std::to_string(run.seed));
  kGeneBitsRange.check(gains.kv_bits, "gains.kv_bits");
  kGeneBitsRange.check(gains.kp_bits, "gains.kp_bits");
  require(gains.kv_min > 0 && std::isfinite(gains.kv_min), "gains.kv_min", "a finite gain > 0",
          core::format_number(gains.kv_min));
  require(gains.kv_max > gains.kv_min && std::isfinite(gains.kv_max), "gains.kv_max",
          fmt::format("a finite gain > kv_min = {}", gains.kv_min),
          core::format_number(gains.kv_max));
  require(gains.kp_min > 0 && std::isfinite(gains.kp_min), "gains.kp_min", "a finite gain > 0",
          core::format_number(gains.kp_min));
  require(gains.kp_max > gains.kp_min && std::isfinite(gains.kp_max), "gains.kp_max",
          fmt::format("a finite gain > kp_min = {}", gains.kp_min),
          core::format_number(gains.kp_max));
  require(gains.manual_kv >= gains.kv_min && gains.manual_kv <= gains.kv_max, "gains.manual_kv",
          fmt::format("a gain in [kv_min, kv_max] = [{}, {}]", gains.kv_min, gains.kv_max),
          core::format_number(gains.manual_kv));
  require(gains.manual_kp >= gains.kp_min && gains.manual_kp <= gains.kp_max, "gains.manual_kp",
          fmt::format("a gain in [kp_min, kp_max] = [{}, {}]", gains.kp_min, gains.kp_max),
          core::format_number(gains.manual_kp));
  const auto half_width = [](double h, const char* field, bool zero_allowed) {
    require(std::isfinite(h) && (zero_allowed ? h >= 0 : h > 0), field,
            zero_allowed ? "a finite half-width >= 0" : "a finite half-width > 0",
            core::format_number(h));
  };
  half_width(gains.initial_kv_half_width, "gains.initial_kv_half_width", true);
  half_width(gains.initial_kp_half_width, "gains.initial_kp_half_width", true);
  half_width(vss.kv_half_width, "vss.kv_half_width", false);
  half_width(vss.kp_half_width, "vss.kp_half_width", false);
  require(vss.relative_tolerance >= 0 && vss.relative_tolerance < 1, "vss.relative_tolerance",
          "a value in [0, 1)", core::format_number(vss.relative_tolerance));
  const auto limits = [&](const std::array<double, 2>& l, const char* field, const char* gain,
                          double lo, double hi) {
    require(std::isfinite(l[0]) && std::isfinite(l[1]) && l[0] > 0 && l[0] < l[1], field,
            "[min, max] with 0 < min < max, both finite", fmt::format("[{}, {}]", l[0], l[1]));
    // Only "recentred" uses the limits; they must then hold the original space.
    // (In this member function `ga` is the [ga] member, hence the namespace's full name.)
    if (vss.space == vssga::ga::NarrowingMode::Recentred) {
      require(l[0] <= lo && l[1] >= hi, field,
              fmt::format("limits containing [{0}_min, {0}_max] = [{1}, {2}]", gain, lo, hi),
              fmt::format("[{}, {}]", l[0], l[1]));
    }
  };
  limits(vss.kp_limits, "vss.kp_limits", "kp", gains.kp_min, gains.kp_max);
  limits(vss.kv_limits, "vss.kv_limits", "kv", gains.kv_min, gains.kv_max);
  kPopulationRange.check(ga.population, "ga.population");
  check_algorithm_settings(*this);
  kGenerationsRange.check(ga.generations, "ga.generations");
  // Bounded memory: the evaluation cache and the checkpoint grow with the evaluations of a
  // case (at most about 1.5 KiB each at the peak of a checkpoint write, docs/RELIABILITY.md).
  require(
      ga.population * (ga.generations + 1) <= kMaxEvaluations,
      "ga.population * (ga.generations + 1)",
      fmt::format("at most {} evaluations per case (memory: up to 1.5 KiB each)", kMaxEvaluations),
      fmt::format("{} * {} = {}", ga.population, ga.generations + 1,
                  ga.population * (ga.generations + 1)));
  require(ga.elites >= 0 && ga.elites + 1 < ga.population, "ga.elites",
          fmt::format("0 <= elites < population - 1 = {}", ga.population - 1),
          std::to_string(ga.elites));
  require(ga.tournament_size >= 1 && ga.tournament_size <= ga.population, "ga.tournament_size",
          fmt::format("1..population = 1..{}", ga.population), std::to_string(ga.tournament_size));
  kVssGenerationsRange.check(vss.window_generations, "vss.window_generations");
  kVssGenerationsRange.check(vss.narrowed_generations, "vss.narrowed_generations");
  kSubstepsRange.check(simulation.substeps, "simulation.substeps");
  if (const auto& seed = simulation.servo.noise_seed) {
    require(*seed >= 0, "simulation.noise_seed", "a seed >= 0", std::to_string(*seed));
  }
  if (const auto& delay = simulation.servo.delay_periods) {
    require(*delay >= 0 && *delay <= sim::ServoLoopConfig::kMaxDelayPeriods,
            "simulation.delay_periods",
            fmt::format("an integer in 0..{}", sim::ServoLoopConfig::kMaxDelayPeriods),
            std::to_string(*delay));
  }
  const std::int64_t lanes = simulation.lanes;
  require(lanes == 0 || lanes == 1 || lanes == 2 || lanes == 4 || lanes == 8, "simulation.lanes",
          "0 (automatic), 1 (scalar), 2, 4 or 8", std::to_string(lanes));
  // Whether this CPU runs the width is checked where a run starts (a sweep file is read on
  // machines that do not run it: sweep merge, --print-plan, another node of an MPI job).
  // The GA and simulator validate the rest with their own field names.
  make_ga_config(*this).validate("ga.");
  const sim::SimulationConfig simulator_settings = make_simulation_config(*this);
  for (const int c : run.cases) simulator_settings.validate(make_trajectory_config(*this, c));
  // Finally what only a simulator knows: the controller's model (model_error) and, for every
  // case, a path the arm can follow (inverse kinematics along it). Checked here, before a
  // run creates a single file, rather than half-way through a run.
  const sim::RobotModel robot = tuning_robot(*this);
  (void)controller_model(*this, robot);  // a model_error field, named without a case
  if (!scenarios.empty()) {
    // Each scenario as a run of its own, its errors named by its index and key.
    for (const auto* list : {&scenarios, &validation}) {
      for (std::size_t i = 0; i < list->size(); ++i) {
        const Scenario& s = (*list)[i];
        try {
          scenario_config(*this, s).validate();
        } catch (const InputError& e) {
          throw scenario_error(
              e, s, fmt::format("{}[{}]", list == &scenarios ? "scenarios" : "validation", i));
        }
      }
    }
    return;
  }
  for (const int c : run.cases) {
    try {
      (void)make_case_simulator(*this, robot, c);
    } catch (const InputError& e) {
      if (run.cases.size() == 1) throw;
      throw e.with_context(fmt::format("case {}", c));
    }
  }
}

TuneConfig parse_tune_config(const std::string& toml_text, const std::string& source) {
  const toml::table table = parse_toml(toml_text, source);
  check_tune_config_keys(table, "");
  TuneConfig config;
  std::vector<Field> known = fields(config);
  for (Field& f : known) {
    if (const toml::node* value = table[f.section][f.key].node()) {
      f.read(*value, f.section + "." + f.key);
    }
  }
  if (const toml::node* list = table.get("scenarios")) {
    config.scenarios = parse_scenario_list(*list, "scenarios");
    if (const toml::node* cases = table["run"]["cases"].node()) {
      throw InputError("run.cases",
                       "no run.cases with [[scenarios]] (each scenario names its case)",
                       fmt::format("run.cases = {} and {} scenarios", toml_value_text(*cases),
                                   config.scenarios.size()));
    }
  }
  if (const toml::node* list = table.get("validation")) {
    config.validation = parse_scenario_list(*list, "validation");
  }
  config.validate();
  return config;
}

void check_tune_config_keys(const toml::table& table, const std::string& prefix) {
  toml::table sections = table;
  sections.erase("scenarios");  // arrays of tables, checked by parse_scenario_list
  sections.erase("validation");
  check_known_keys(sections, tune_config_keys(), prefix);
}

const std::vector<TomlKey>& tune_config_keys() {
  static const std::vector<TomlKey> keys = [] {
    TuneConfig defaults;
    std::vector<TomlKey> out;
    for (const Field& f : fields(defaults)) out.push_back({f.section, f.key});
    return out;
  }();
  return keys;
}

toml::table to_toml_table(const TuneConfig& config) {
  TuneConfig copy = config;
  toml::table table;
  for (const Field& f : fields(copy)) f.put(table);
  return table;
}

std::string to_toml(const TuneConfig& config) {
  TuneConfig copy = config;
  std::string out = "# vssga tune configuration (every field; defaults are the method's)\n";
  std::string current;
  for (const Field& f : fields(copy)) {
    if (f.section == "ga" && f.key == "algorithm" && !is_baseline(config)) continue;
    // A run option, not part of the configuration (SimulationSettings::lanes).
    if (f.section == "simulation" && f.key == "lanes") continue;
    if (f.is_set && !f.is_set()) continue;  // a servo-loop key the configuration did not set
    if (f.section != current) {
      out += fmt::format("{}[{}]\n", current.empty() ? "" : "\n", f.section);
      current = f.section;
    }
    out += fmt::format("{} = {}\n", f.key, f.write());
  }
  out += scenario_list_text(config.scenarios, "scenarios");
  out += scenario_list_text(config.validation, "validation");
  return out;
}

std::string config_hash(const TuneConfig& config) {
  return fnv1a_64_hex(to_toml(config));
}

ga::GaConfig make_ga_config(const TuneConfig& c) {
  ga::GaConfig g;
  g.population = static_cast<std::size_t>(std::max<std::int64_t>(c.ga.population, 0));
  g.elites = static_cast<std::size_t>(std::max<std::int64_t>(c.ga.elites, 0));
  g.tournament_size = static_cast<std::size_t>(std::max<std::int64_t>(c.ga.tournament_size, 0));
  g.crossover_probability = c.ga.crossover_probability;
  g.swap_probability = c.ga.swap_probability;
  g.mutation_probability = c.ga.mutation_probability;
  g.generations = static_cast<int>(std::clamp<std::int64_t>(c.ga.generations, -1, INT32_MAX));
  g.seed = c.run.seed;
  std::vector<ga::Interval> intervals;
  std::vector<int> bits;
  for (int i = 0; i < 6; ++i) {
    intervals.push_back({c.gains.kv_min, c.gains.kv_max});
    bits.push_back(static_cast<int>(c.gains.kv_bits));
  }
  for (int i = 0; i < 6; ++i) {
    intervals.push_back({c.gains.kp_min, c.gains.kp_max});
    bits.push_back(static_cast<int>(c.gains.kp_bits));
  }
  g.space = ga::SearchSpace(intervals, bits);
  g.initial_center.assign(6, c.gains.manual_kv);
  g.initial_center.resize(12, c.gains.manual_kp);
  g.initial_half_widths.assign(6, c.gains.initial_kv_half_width);
  g.initial_half_widths.resize(12, c.gains.initial_kp_half_width);
  g.stagnation.enabled = c.vss.enabled;
  g.stagnation.window_generations = static_cast<int>(c.vss.window_generations);
  g.stagnation.narrowed_generations = static_cast<int>(c.vss.narrowed_generations);
  g.stagnation.half_widths.assign(6, c.vss.kv_half_width);
  g.stagnation.half_widths.resize(12, c.vss.kp_half_width);
  g.stagnation.relative_tolerance = c.vss.relative_tolerance;
  g.stagnation.mode = c.vss.space;
  g.stagnation.hard_limits.assign(6, ga::Interval{c.vss.kv_limits[0], c.vss.kv_limits[1]});
  g.stagnation.hard_limits.resize(12, ga::Interval{c.vss.kp_limits[0], c.vss.kp_limits[1]});
  return g;
}

ga::NarrowingMode parse_vss_space(const std::string& text, const std::string& field) {
  if (text == "recentred") return ga::NarrowingMode::Recentred;
  if (text == "confined") return ga::NarrowingMode::Confined;
  throw InputError(field, "recentred or confined", fmt::format("\"{}\"", text));
}

sim::ServoLoopConfig ServoSettings::loop() const {
  sim::ServoLoopConfig loop = sim::servo_loop_of(plant);
  if (counts_per_rad) loop.counts_per_rad = *counts_per_rad;
  if (velocity_estimate) loop.velocity_estimate = *velocity_estimate;
  if (velocity_cutoff_hz) loop.velocity_cutoff_hz = *velocity_cutoff_hz;
  if (noise_sigma_rad) loop.noise_sigma_rad = *noise_sigma_rad;
  // Range-checked by TuneConfig::validate before a simulator sees them; clamped so that an
  // unchecked configuration cannot wrap around.
  if (noise_seed)
    loop.noise_seed = static_cast<std::uint64_t>(std::max<std::int64_t>(*noise_seed, 0));
  if (delay_periods) {
    loop.delay_periods = static_cast<int>(
        std::clamp<std::int64_t>(*delay_periods, -1, sim::ServoLoopConfig::kMaxDelayPeriods + 1));
  }
  if (torque_limit_nm) loop.torque_limit_nm = *torque_limit_nm;
  return loop;
}

sim::SimulationConfig make_simulation_config(const TuneConfig& c) {
  sim::SimulationConfig s;
  s.servo = c.simulation.servo.loop();
  s.servo_period_s = c.simulation.servo_period_s;
  s.substeps = static_cast<int>(std::clamp<std::int64_t>(c.simulation.substeps, -1, 100000));
  s.integrator = c.simulation.integrator;
  s.plant_friction = c.simulation.friction;
  s.error_measure = c.simulation.error;
  s.divergence_bound_m = c.simulation.divergence_bound_m;
  s.max_condition_number = c.simulation.max_condition_number;
  s.penalty = c.simulation.penalty;
  s.enforce_joint_limits = c.simulation.enforce_joint_limits;
  s.initial_configuration = c.simulation.initial_configuration;
  return s;
}

sim::TrajectoryConfig make_trajectory_config(const TuneConfig& c, int case_number) {
  sim::TrajectoryConfig t = sim::case_trajectory(case_number);
  t.start_m =
      sim::Vector3(c.trajectory.start_m[0], c.trajectory.start_m[1], c.trajectory.start_m[2]);
  t.end_m = sim::Vector3(c.trajectory.end_m[0], c.trajectory.end_m[1], c.trajectory.end_m[2]);
  t.total_time_s = c.trajectory.total_time_s;
  t.ramp_time_s = c.trajectory.ramp_time_s;
  t.sample_period_s = c.trajectory.sample_period_s;
  t.amplitude_m = c.trajectory.amplitude_m;
  t.phase_reference = c.trajectory.phase_reference;
  return t;
}

}  // namespace vssga::app
