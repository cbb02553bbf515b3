#include <doctest/doctest.h>

#include <optional>
#include <vector>

#include "vssga/core/error.hpp"
#include "vssga/ga/stagnation_monitor.hpp"

using namespace vssga::ga;
using vssga::core::InputError;

namespace {

const SearchSpace kOriginal({{0.0, 100.0}}, {8});

StagnationConfig scripted_config() {
  StagnationConfig config;
  config.window_generations = 3;    // W
  config.narrowed_generations = 2;  // T
  config.half_widths = {10.0};
  return config;
}

struct Step {
  int generation;
  double best;
  double best_x;
};

/// Feeds the steps and returns, per step, the transition it caused.
std::vector<std::optional<Transition>> feed(StagnationMonitor& monitor,
                                            const std::vector<Step>& steps) {
  std::vector<std::optional<Transition>> out;
  for (const Step& s : steps) {
    out.push_back(monitor.update(s.generation, s.best, std::vector<double>{s.best_x}, kOriginal));
  }
  return out;
}

// Best cost 10 at generation 0; stagnant to generation 6; 9 at generation 7; 8 at 11.
const std::vector<Step> kScript{{1, 10.0, 50.0}, {2, 10.0, 50.0}, {3, 10.0, 50.0}, {4, 10.0, 50.0},
                                {5, 10.0, 50.0}, {6, 10.0, 50.0}, {7, 9.0, 70.0},  {8, 9.0, 70.0},
                                {9, 9.0, 70.0},  {10, 9.0, 70.0}, {11, 8.0, 95.0}, {12, 8.0, 95.0}};

}  // namespace

TEST_CASE("the monitor narrows after exactly W stagnant generations and restores by both rules") {
  StagnationMonitor monitor(scripted_config(), StagnationMonitor::initial_state(10.0));
  const auto transitions = feed(monitor, kScript);

  std::vector<int> at;
  for (const auto& t : transitions) {
    if (t) at.push_back(t->generation);
  }
  // 3: W = 3 stagnant generations (1, 2, 3). 5: T = 2 narrowed generations without improvement
  // (4, 5). 10: W stagnant generations again (8, 9, 10) after the improvement at 7.
  // 11: the improvement while narrowed restores at once.
  CHECK(at == std::vector<int>{3, 5, 10, 11});

  REQUIRE(transitions[2]);
  CHECK(transitions[2]->from == VssState::Normal);
  CHECK(transitions[2]->to == VssState::Narrowed);
  CHECK(transitions[2]->space_after == SearchSpace({{40.0, 60.0}}, {8}));
  REQUIRE(transitions[4]);
  CHECK(transitions[4]->to == VssState::Normal);
  CHECK(transitions[4]->space_after == kOriginal);
  REQUIRE(transitions[9]);
  CHECK(transitions[9]->space_after == SearchSpace({{60.0, 80.0}}, {8}));
  REQUIRE(transitions[10]);
  CHECK(transitions[10]->from == VssState::Narrowed);
  CHECK(transitions[10]->space_after == kOriginal);

  // After the return the stagnation counter restarted: generation 12 is its first count.
  CHECK(monitor.state() == StagnationState{.state = VssState::Normal,
                                           .stagnant_generations = 1,
                                           .narrowed_generations = 0,
                                           .reference_best_cost = 8.0});
}

TEST_CASE("the monitor continues identically from a copied state") {
  StagnationMonitor whole(scripted_config(), StagnationMonitor::initial_state(10.0));
  const auto expected = feed(whole, kScript);

  StagnationMonitor first(scripted_config(), StagnationMonitor::initial_state(10.0));
  const std::vector<Step> head(kScript.begin(), kScript.begin() + 4);
  const std::vector<Step> tail(kScript.begin() + 4, kScript.end());
  auto got = feed(first, head);
  StagnationMonitor resumed(scripted_config(), first.state());  // a checkpoint round trip
  const auto rest = feed(resumed, tail);
  got.insert(got.end(), rest.begin(), rest.end());
  CHECK(got == expected);
  CHECK(resumed.state() == whole.state());
}

TEST_CASE("a relative tolerance demands a minimum improvement before the counter restarts") {
  StagnationConfig config = scripted_config();
  config.relative_tolerance = 0.1;
  StagnationMonitor monitor(config, StagnationMonitor::initial_state(10.0));
  const SearchSpace& o = kOriginal;
  const std::vector<double> x{50.0};
  CHECK_FALSE(monitor.update(1, 9.5, x, o));  // 5% better: not enough
  CHECK(monitor.state().stagnant_generations == 1);
  CHECK_FALSE(monitor.update(2, 8.9, x, o));  // below 10 * 0.9: counts
  CHECK(monitor.state().stagnant_generations == 0);
  CHECK(monitor.state().reference_best_cost == 8.9);
  CHECK_FALSE(monitor.update(3, 8.5, x, o));
  CHECK_FALSE(monitor.update(4, 8.2, x, o));
  CHECK(monitor.state().stagnant_generations == 2);
  CHECK(monitor.update(5, 8.1, x, o));  // 8.1 > 8.01: third stagnant generation narrows
}

TEST_CASE("a disabled monitor never changes the space") {
  StagnationConfig config = scripted_config();
  config.enabled = false;
  StagnationMonitor monitor(config, StagnationMonitor::initial_state(10.0));
  bool none = true;
  for (int g = 1; g <= 100; ++g)
    none = none && !monitor.update(g, 10.0, std::vector<double>{50.0}, kOriginal);
  CHECK(none);
  CHECK(monitor.state() == StagnationMonitor::initial_state(10.0));
}

TEST_CASE("StagnationConfig validation names the field") {
  StagnationConfig config = scripted_config();
  CHECK_NOTHROW(config.validate(1));
  config.window_generations = 0;
  CHECK_THROWS_WITH_AS(config.validate(1, "stagnation."),
                       "stagnation.window_generations: expected 1 to 10000000, found 0",
                       InputError);
  config = scripted_config();
  config.narrowed_generations = -2;
  CHECK_THROWS_WITH_AS(config.validate(1), "narrowed_generations: expected 1 to 10000000, found -2",
                       InputError);
  config = scripted_config();
  config.relative_tolerance = 1.0;
  CHECK_THROWS_WITH_AS(config.validate(1),
                       "relative_tolerance: expected a value in [0, 1), found 1", InputError);
  config = scripted_config();
  CHECK_THROWS_WITH_AS(config.validate(12),
                       "half_widths: expected 12 values (one per gene), found 1", InputError);
  config.half_widths = {5.0, 0.0};
  CHECK_THROWS_WITH_AS(config.validate(2), "half_widths[1]: expected a finite value > 0, found 0",
                       InputError);
  config.enabled = false;  // half-widths are unused then
  config.half_widths.clear();
  CHECK_NOTHROW(config.validate(12));
}

TEST_CASE("VssState and Transition print in words") {
  CHECK(fmt::format("{}", VssState::Normal) == "normal");
  CHECK(fmt::format("{}", VssState::Narrowed) == "narrowed");
  const Transition t{3, VssState::Normal, VssState::Narrowed, SearchSpace({{40.0, 60.0}}, {8})};
  CHECK(fmt::format("{}", t) == "generation 3: normal -> narrowed, space {[40, 60]/8}");
}
