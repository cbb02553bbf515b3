// The tune configuration: every field range-checked with a clear error; TOML round trip.
#include <doctest/doctest.h>

#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/error.hpp"

namespace {

using namespace vssga;

std::string error_of(const std::string& toml) {
  try {
    (void)app::parse_tune_config(toml, "test.toml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("tune config: the defaults are the method's and survive a TOML round trip") {
  const app::TuneConfig defaults;
  CHECK(defaults.ga.population == 100);
  CHECK(defaults.ga.generations == 200);
  CHECK(defaults.ga.elites == 6);
  CHECK(defaults.ga.crossover_probability == 0.875);
  CHECK(defaults.ga.mutation_probability == 0.01);
  const std::string text = app::to_toml(defaults);
  const app::TuneConfig parsed = app::parse_tune_config(text, "round-trip");
  CHECK(app::to_toml(parsed) == text);
  CHECK(app::config_hash(parsed) == app::config_hash(defaults));
}

TEST_CASE("tune config: a changed field changes the hash") {
  app::TuneConfig config;
  const std::string before = app::config_hash(config);
  config.run.seed = 2;
  CHECK(app::config_hash(config) != before);
}

TEST_CASE("tune config: simulation.lanes is read and checked but, like threads, not hashed") {
  const app::TuneConfig defaults;
  CHECK(defaults.simulation.lanes == 0);
  const app::TuneConfig scalar = app::parse_tune_config("[simulation]\nlanes = 1\n", "t.toml");
  CHECK(scalar.simulation.lanes == 1);
  // Every width gives the same bits: no part of the configuration's text or hash.
  CHECK(app::to_toml(scalar) == app::to_toml(defaults));
  CHECK(app::to_toml(scalar).find("lanes") == std::string::npos);
  CHECK(app::config_hash(scalar) == app::config_hash(defaults));
  // 2 is SSE2's register width, on every x86-64.
  CHECK(app::parse_tune_config("[simulation]\nlanes = 2\n", "t.toml").simulation.lanes == 2);
  CHECK(error_of("[simulation]\nlanes = 3\n") ==
        "simulation.lanes: expected 0 (automatic), 1 (scalar), 2, 4 or 8, found 3");
  CHECK(error_of("[simulation]\nlanes = -1\n") ==
        "simulation.lanes: expected 0 (automatic), 1 (scalar), 2, 4 or 8, found -1");
  CHECK(error_of("[simulation]\nlanes = \"auto\"\n").starts_with("simulation.lanes: expected"));
}

TEST_CASE("tune config: an unknown key is refused with the nearest valid key") {
  CHECK(error_of("[ga]\npopulaton = 10\n") ==
        "ga.populaton: expected a known key (did you mean ga.population?), found an unknown key");
  CHECK(error_of("[simulaton]\n") ==
        "simulaton: expected a known section (did you mean [simulation]?), found an unknown "
        "section");
}

TEST_CASE("tune config: population <= elites + 1 is refused") {
  CHECK(error_of("[ga]\npopulation = 7\n") ==
        "ga.elites: expected 0 <= elites < population - 1 = 6, found 6");
}

TEST_CASE("tune config: a probability outside [0, 1] is refused") {
  CHECK(error_of("[ga]\nmutation_probability = 1.5\n")
            .starts_with("ga.mutation_probability: expected"));
  CHECK(error_of("[ga]\ncrossover_probability = -0.1\n")
            .starts_with("ga.crossover_probability: expected"));
}

TEST_CASE("tune config: bits outside 1..32 are refused") {
  CHECK(error_of("[gains]\nkp_bits = 0\n") ==
        "gains.kp_bits: expected an integer in 1..32, found 0");
  CHECK(error_of("[gains]\nkv_bits = 33\n") ==
        "gains.kv_bits: expected an integer in 1..32, found 33");
}

TEST_CASE("tune config: an empty search interval is refused") {
  CHECK(error_of("[gains]\nkp_min = 5000\nkp_max = 5000\n") ==
        "gains.kp_max: expected a finite gain > kp_min = 5000, found 5000");
}

TEST_CASE("tune config: generations < 1 and huge values are refused") {
  CHECK(error_of("[ga]\ngenerations = 0\n") ==
        "ga.generations: expected an integer in 1..10000000, found 0");
  CHECK(error_of("[ga]\npopulation = 1000000000\n") ==
        "ga.population: expected an integer in 2..1000000, found 1000000000");
}

TEST_CASE("tune config: wrong types and malformed TOML are named") {
  CHECK(error_of("[ga]\npopulation = \"many\"\n") ==
        "ga.population: expected an integer, found a string");
  CHECK(error_of("[ga\n").starts_with("test.toml:1:"));
  CHECK(error_of("[simulation]\nintegrator = \"rk5\"\n") ==
        "simulation.integrator: expected rk4 or euler, found \"rk5\"");
  CHECK(error_of("[simulation]\nservo_period_s = 0.003\n") ==
        "simulation.servo_period_s: expected a period that divides the sample period 0.01 s, "
        "found 0.003");
  CHECK(error_of("[run]\ncases = [5]\n") ==
        "run.cases: expected case numbers 1, 2, 3 or 4, found 5");
}

TEST_CASE("tune config: vss.space and the hard limits, their defaults and their errors") {
  const app::TuneConfig defaults;
  CHECK(defaults.vss.space == ga::NarrowingMode::Recentred);
  CHECK(defaults.vss.kp_limits == std::array<double, 2>{1.0, 1e7});
  CHECK(defaults.vss.kv_limits == std::array<double, 2>{1.0, 1e5});
  const ga::GaConfig ga = app::make_ga_config(defaults);
  CHECK(ga.stagnation.mode == ga::NarrowingMode::Recentred);
  REQUIRE(ga.stagnation.hard_limits.size() == 12);
  CHECK(ga.stagnation.hard_limits[0] == ga::Interval{1.0, 1e5});
  CHECK(ga.stagnation.hard_limits[11] == ga::Interval{1.0, 1e7});
  const app::TuneConfig confined =
      app::parse_tune_config("[vss]\nspace = \"confined\"\nkp_limits = [2, 5e7]\n", "t.toml");
  CHECK(app::make_ga_config(confined).stagnation.mode == ga::NarrowingMode::Confined);
  CHECK(confined.vss.kp_limits == std::array<double, 2>{2.0, 5e7});
  CHECK(app::to_toml(defaults).find("space = \"recentred\"\nkp_limits = [1.0, 10000000.0]\n"
                                    "kv_limits = [1.0, 100000.0]\n") != std::string::npos);
  CHECK(error_of("[vss]\nspace = \"inside\"\n") ==
        "vss.space: expected recentred or confined, found \"inside\"");
  CHECK(error_of("[vss]\nkp_limits = [1]\n") ==
        "vss.kp_limits: expected an array of 2 numbers [min, max], found 1 items");
  CHECK(error_of("[vss]\nkv_limits = 3\n") ==
        "vss.kv_limits: expected an array of 2 numbers [min, max], found an integer");
  CHECK(error_of("[vss]\nkv_limits = [0, 100]\n") ==
        "vss.kv_limits: expected [min, max] with 0 < min < max, both finite, found [0, 100]");
  CHECK(error_of("[vss]\nkp_limits = [1, 20000]\n") ==
        "vss.kp_limits: expected limits containing [kp_min, kp_max] = [1000, 35000], found "
        "[1, 20000]");
  // Unused under "confined": only their own form is checked.
  CHECK(error_of("[vss]\nspace = \"confined\"\nkp_limits = [1, 20000]\n") == "(no error)");
}
