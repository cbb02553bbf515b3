// pagmo's algorithms as equal-budget baselines: complete run directories, the budget, the
// same files for the same seed (and any thread count), the adapter's fitness, bad input.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vssga/app/baselines/pagmo_baselines.hpp"
#include "vssga/app/sweep/sweep_runner.hpp"
#include "vssga/app/sweep/sweep_spec.hpp"
#include "vssga/app/tune/algorithm_choice.hpp"
#include "vssga/app/tune/case_simulator.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/app/tune/search_box.hpp"
#include "vssga/app/tune/simulation_setup.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/error.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"
#include "vssga/core/rng_streams.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vssga;

const char* kAlgorithms[] = {"sga",   "de",   "sade",       "de1220",    "pso",  "pso_gen",
                             "cmaes", "xnes", "cmaes-ipop", "xnes-ipop", "gaco", "sea"};

class Scratch {
 public:
  explicit Scratch(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("vssga-test-baselines-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string text_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

/// Two cases, population 8, 2 generations (budget 24), a 0.5 s trajectory.
app::TuneConfig tiny_config(const std::string& algorithm) {
  app::TuneConfig config;
  config.run.cases = {1, 3};
  config.run.seed = 7;
  config.ga.population = 8;
  config.ga.generations = 2;
  config.trajectory.total_time_s = 0.5;
  config.trajectory.ramp_time_s = 0.125;
  config.ga.algorithm = algorithm;
  return config;
}

int run(const app::TuneConfig& config, const fs::path& dir, std::size_t threads) {
  app::register_pagmo_baselines();
  app::TuneRunOptions options;
  options.threads = threads;
  options.quiet = true;
  return app::run_tuning(config, dir, options);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  return out;
}

/// history.csv: one row per generation, best-so-far never rising; returns the evaluations.
std::size_t check_history(const fs::path& path, double best_ev) {
  std::istringstream in(text_of(path));
  std::string line;
  REQUIRE(std::getline(in, line));
  const std::vector<std::string> header = split(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_gen = column("generation"), c_best = column("best_ev"),
                    c_eval = column("evaluations");
  std::size_t evaluations = 0;
  int expected_generation = 0;
  double previous = 1e300;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    REQUIRE(f.size() == header.size());
    CHECK(std::stoi(f[c_gen]) == expected_generation++);
    const double best = std::stod(f[c_best]);
    CHECK(best <= previous);
    previous = best;
    evaluations += std::stoul(f[c_eval]);
  }
  CHECK(expected_generation >= 2);
  CHECK(previous == doctest::Approx(best_ev).epsilon(1e-12));
  return evaluations;
}

bool deterministic(const std::string& relative) {
  return relative.find("timing.csv") == std::string::npos &&
         relative.find(".png") == std::string::npos && relative.find(".svg") == std::string::npos;
}

}  // namespace

TEST_CASE(
    "baselines: every pagmo algorithm writes a complete run within the budget, "
    "the same files for the same seed at 1 and 3 threads") {
  for (const char* algorithm : kAlgorithms) {
    INFO("algorithm " << std::string(algorithm));
    Scratch scratch(algorithm);
    const app::TuneConfig config = tiny_config(algorithm);
    const std::size_t budget = 8 * 3;
    const fs::path a = scratch.path() / "a", b = scratch.path() / "b";
    REQUIRE(run(config, a, 1) == 0);
    for (const char* file : {"config.toml", "summary.md", "summary.csv"})
      CHECK(fs::is_regular_file(a / file));
    CHECK(text_of(a / "config.toml").find(fmt::format("algorithm = \"{}\"", algorithm)) !=
          std::string::npos);
    for (const int c : config.run.cases) {
      const fs::path case_dir = a / fmt::format("case{}", c);
      for (const char* file : {"best.json", "history.csv", "transitions.csv", "timing.csv"})
        CHECK(fs::is_regular_file(case_dir / file));
      CHECK_FALSE(fs::exists(case_dir / "checkpoint.json"));
      const nlohmann::json best = nlohmann::json::parse(text_of(case_dir / "best.json"));
      CHECK(best["algorithm"] == algorithm);
      CHECK(best["baseline"]["pagmo_version"].is_string());
      CHECK(best["baseline"]["parameters"].get<std::string>().find("Seed") != std::string::npos);
      const std::size_t evaluations = best["evaluations"].get<std::size_t>();
      CHECK(evaluations <= budget);
      CHECK(evaluations + (std::string(algorithm) == "sea" ? 1 : 8) > budget);  // budget used
      CHECK(check_history(case_dir / "history.csv", best["Ev"].get<double>()) == evaluations);
      CHECK(best["kv"].size() == 6);
      CHECK(best["kp"].size() == 6);
    }
    REQUIRE(run(config, b, 3) == 0);
    const std::vector<std::string> files = files_under(a);
    CHECK(files == files_under(b));
    for (const std::string& f : files) {
      if (!deterministic(f)) continue;
      INFO("file " << f);
      CHECK(text_of(a / f) == text_of(b / f));
    }
  }
}

TEST_CASE("baselines: generation 0 is the VSS-GA's initial population (same Ev, same points)") {
  Scratch scratch("generation0");
  app::TuneConfig ga_config = tiny_config("vss-ga");
  ga_config.run.cases = {1};
  app::TuneConfig de_config = tiny_config("de");
  de_config.run.cases = {1};
  REQUIRE(run(ga_config, scratch.path() / "ga", 2) == 0);
  REQUIRE(run(de_config, scratch.path() / "de", 2) == 0);
  const auto row1 = [](const fs::path& history) {
    std::istringstream in(text_of(history));
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    return row;
  };
  CHECK(row1(scratch.path() / "ga/case1/history.csv") ==
        row1(scratch.path() / "de/case1/history.csv"));
}

TEST_CASE("baselines: the adapter's fitness is GainTuningProblem::evaluate; batch == serial") {
  const app::TuneConfig config = tiny_config("pso_gen");
  const sim::SimulationConfig sim_config = app::make_simulation_config(config);
  auto simulator = std::make_shared<const sim::Simulator>(
      sim::puma560(), sim::puma560(), app::make_trajectory_config(config, 1), sim_config);
  const app::GainTuningProblem tuning(simulator);
  const core::ContainedProblem problem(tuning, sim_config.penalty, {});
  core::BatchEvaluator evaluator(problem, 3);
  std::vector<double> lower(6, config.gains.kv_min), upper(6, config.gains.kv_max);
  lower.resize(12, config.gains.kp_min);
  upper.resize(12, config.gains.kp_max);
  // Ten points across the box, one of them a corner (low gains: likely penalized).
  std::vector<double> points;
  core::Rng rng(42);
  for (int i = 0; i < 10; ++i)
    for (std::size_t j = 0; j < 12; ++j)
      points.push_back(i == 0 ? lower[j] : rng.uniform(lower[j], upper[j]));
  const std::vector<double> serial =
      app::pagmo_fitness(problem, evaluator, lower, upper, points, false);
  const std::vector<double> batch =
      app::pagmo_fitness(problem, evaluator, lower, upper, points, true);
  REQUIRE(serial.size() == 10);
  REQUIRE(batch.size() == 10);
  const auto ws = tuning.make_workspace();
  for (std::size_t i = 0; i < 10; ++i) {
    INFO("point " << i);
    const core::EvaluationResult direct =
        tuning.evaluate(std::span<const double>(points).subspan(i * 12, 12), *ws);
    CHECK(std::bit_cast<std::uint64_t>(serial[i]) == std::bit_cast<std::uint64_t>(direct.cost));
    CHECK(std::bit_cast<std::uint64_t>(batch[i]) == std::bit_cast<std::uint64_t>(serial[i]));
  }
}

TEST_CASE("baselines: bad input is refused before anything is written") {
  app::TuneConfig config = tiny_config("cmaes-ish");
  try {
    config.validate();
    FAIL("an unknown algorithm was accepted");
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    CHECK(what.find("ga.algorithm") != std::string::npos);
    for (const char* name : kAlgorithms) CHECK(what.find(name) != std::string::npos);
    CHECK(what.find("vss-ga") != std::string::npos);
  }
  config = tiny_config("cmaes");
  config.vss.enabled = false;
  CHECK_THROWS_WITH_AS(config.validate(), doctest::Contains("vss.enabled"), core::InputError);
  config = tiny_config("de");
  config.vss.window_generations = 3;
  CHECK_THROWS_WITH_AS(config.validate(), doctest::Contains("vss.window_generations"),
                       core::InputError);
  config = tiny_config("sga");
  config.ga.mutation_probability = 0.2;
  CHECK_THROWS_WITH_AS(config.validate(), doctest::Contains("ga.mutation_probability"),
                       core::InputError);
  config = tiny_config("sade");
  config.ga.population = 5;
  CHECK_THROWS_WITH_AS(config.validate(), doctest::Contains("ga.population"), core::InputError);
  // The VSS-GA keeps every setting.
  config = tiny_config("vss-ga");
  config.vss.enabled = false;
  config.vss.window_generations = 3;
  CHECK_NOTHROW(config.validate());
}

TEST_CASE("baselines: a VSS-GA configuration's TOML (and hash) has no algorithm line") {
  const app::TuneConfig ga = tiny_config("vss-ga");
  CHECK(app::to_toml(ga).find("algorithm") == std::string::npos);
  CHECK(app::parse_tune_config(app::to_toml(tiny_config("gaco")), "test").ga.algorithm == "gaco");
}

namespace {

/// One case, population 10, 6 generations: a budget of 70 evaluations (sea: 60 generations
/// after generation 0).
app::TuneConfig resume_config(const std::string& algorithm) {
  app::TuneConfig config = tiny_config(algorithm);
  config.run.cases = {1};
  config.ga.population = 10;
  config.ga.generations = 6;
  return config;
}

int run_stopped(const app::TuneConfig& config, const fs::path& dir, std::size_t threads,
                int stop_after) {
  app::register_pagmo_baselines();
  app::TuneRunOptions options;
  options.threads = threads;
  options.quiet = true;
  options.stop_after_generation = stop_after;
  return app::run_tuning(config, dir, options);
}

/// The checkpoint's state line as JSON, and the file rebuilt from an edited one (a valid
/// header and checksum, so that only the content is judged).
nlohmann::json state_line(const fs::path& checkpoint) {
  const std::string text = text_of(checkpoint);
  const std::size_t newline = text.find('\n');
  return nlohmann::json::parse(text.substr(newline + 1));
}
void write_state_line(const fs::path& checkpoint, const nlohmann::json& state,
                      const std::string& hash) {
  std::ofstream(checkpoint, std::ios::binary | std::ios::trunc)
      << app::checkpoint_file_text(state.dump(), {hash, 1});
}

std::string refusal(const app::TuneConfig& config, const fs::path& dir) {
  try {
    (void)run(config, dir, 2);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE(
    "baselines: every pagmo algorithm stopped after generation 3 and resumed continues from its "
    "checkpoint to the files of an uninterrupted run, byte for byte (pso_gen and gaco at 1 and "
    "2 threads)") {
  for (const char* algorithm : kAlgorithms) {
    const bool batch = std::string(algorithm) == "pso_gen" || std::string(algorithm) == "gaco";
    for (const std::size_t threads :
         batch ? std::vector<std::size_t>{1, 2} : std::vector<std::size_t>{2}) {
      INFO("algorithm " << std::string(algorithm) << ", " << threads << " threads");
      Scratch scratch(fmt::format("resume-{}-{}", algorithm, threads));
      const app::TuneConfig config = resume_config(algorithm);
      const fs::path whole = scratch.path() / "whole", stopped = scratch.path() / "stopped";
      REQUIRE(run(config, whole, threads) == 0);
      REQUIRE(run_stopped(config, stopped, threads, 3) == 130);
      const fs::path case_dir = stopped / "case1";
      REQUIRE(fs::exists(case_dir / "checkpoint.vck"));
      CHECK_FALSE(fs::exists(case_dir / "best.json"));
      const std::string history = text_of(case_dir / "history.csv");
      CHECK(std::count(history.begin(), history.end(), '\n') == 5);  // header, generations 0-3
      const nlohmann::json saved = state_line(case_dir / "checkpoint.vck");
      CHECK(saved["next_generation"] == 4);
      CHECK(saved["baseline"].is_string());
      // The first session's wall times: a resume that ran generations 0 to 3 again would
      // measure them anew.
      const std::string first_timing = text_of(case_dir / "timing.csv");
      REQUIRE(run(config, stopped, threads) == 0);  // what --resume does
      CHECK_FALSE(fs::exists(case_dir / "checkpoint.vck"));
      CHECK(text_of(case_dir / "timing.csv").rfind(first_timing, 0) == 0);
      const std::vector<std::string> files = files_under(whole);
      CHECK(files == files_under(stopped));
      for (const std::string& f : files) {
        if (!deterministic(f)) continue;
        INFO("file " << f);
        CHECK(text_of(whole / f) == text_of(stopped / f));
      }
    }
  }
}

TEST_CASE(
    "baselines: a checkpoint of another algorithm, another pagmo, with costs missing, or without "
    "the baseline state is refused naming the file") {
  Scratch scratch("resume-refusals");
  const app::TuneConfig de = resume_config("de"), pso = resume_config("pso");
  const fs::path de_dir = scratch.path() / "de", pso_dir = scratch.path() / "pso";
  REQUIRE(run_stopped(de, de_dir, 2, 2) == 130);
  REQUIRE(run_stopped(pso, pso_dir, 2, 2) == 130);
  const fs::path checkpoint = pso_dir / "case1" / "checkpoint.vck";
  const std::string pso_checkpoint = text_of(checkpoint);
  const std::string hash = app::config_hash(pso);
  const auto restore = [&] {
    std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << pso_checkpoint;
  };
  const auto refused = [&](const std::vector<std::string>& words) {
    const std::string before = text_of(checkpoint);
    const std::string what = refusal(pso, pso_dir);
    INFO("refusal: " << what);
    CHECK(what.find("checkpoint " + checkpoint.string()) != std::string::npos);
    for (const std::string& w : words) CHECK(what.find(w) != std::string::npos);
    CHECK(text_of(checkpoint) == before);  // a refused resume leaves the checkpoint as it was
    restore();
  };

  // de's checkpoint in pso's case: another configuration (ga.algorithm is in the hash).
  fs::copy_file(de_dir / "case1" / "checkpoint.vck", checkpoint,
                fs::copy_options::overwrite_existing);
  refused({"expected a checkpoint of this configuration", app::config_hash(de)});

  // The same with pso's hash put on it: the plugin names both algorithms.
  write_state_line(checkpoint, state_line(de_dir / "case1" / "checkpoint.vck"), hash);
  refused({"the state of a de run, not of pso"});

  const nlohmann::json state = state_line(checkpoint);
  nlohmann::json baseline = nlohmann::json::parse(state["baseline"].get<std::string>());
  const auto with_baseline = [&](const nlohmann::json& b) {
    nlohmann::json edited = state;
    edited["baseline"] = b.dump();
    return edited;
  };

  nlohmann::json other_pagmo = baseline;
  other_pagmo["pagmo_version"] = "1.0.0";
  write_state_line(checkpoint, with_baseline(other_pagmo), hash);
  refused({"a run of pagmo 1.0.0"});

  nlohmann::json fewer_costs = baseline;
  const std::string costs = baseline["costs"].get<std::string>();
  fewer_costs["costs"] = costs.substr(0, costs.size() - 16);
  write_state_line(checkpoint, with_baseline(fewer_costs), hash);
  refused({"asked for more than the"});

  nlohmann::json no_baseline = state;
  no_baseline.erase("baseline");
  write_state_line(checkpoint, no_baseline, hash);
  refused({"the state of a pso run", "a VSS-GA checkpoint"});

  // Untouched, it resumes.
  CHECK(run(pso, pso_dir, 2) == 0);
}

namespace {

/// A box so narrow (Kp within 1e-3, Kv within 1e-4 of a point) that every Ev of it agrees to
/// far better than ftol = 1e-6: cmaes converges at once and restarts at every step, xnes after
/// the TolHistFun window (10 + ceil(30 * 12 / 8) = 55 generations). Population 8, budget
/// 8 x (generations + 1), a 0.5 s trajectory.
app::TuneConfig converging_config(const std::string& algorithm, std::int64_t generations) {
  app::TuneConfig config = tiny_config(algorithm);
  config.run.cases = {1};
  config.ga.generations = generations;
  config.gains.kp_min = 10000;
  config.gains.kp_max = 10000.001;
  config.gains.kv_min = 200;
  config.gains.kv_max = 200.0001;
  config.gains.manual_kp = 10000.0005;
  config.gains.manual_kv = 200.00005;
  config.gains.initial_kp_half_width = 0.0005;
  config.gains.initial_kv_half_width = 0.00005;
  return config;
}

/// Every point of history.csv's best gains inside the configuration's box.
void check_best_gains_in_box(const fs::path& history, const app::TuneConfig& config) {
  std::istringstream in(text_of(history));
  std::string line;
  REQUIRE(std::getline(in, line));
  const std::vector<std::string> header = split(line);
  const auto kv1 =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), "kv1") - header.begin());
  REQUIRE(kv1 + 12 <= header.size());
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    for (std::size_t i = 0; i < 6; ++i) {
      const double kv = std::stod(f[kv1 + i]), kp = std::stod(f[kv1 + 6 + i]);
      CHECK(kv >= config.gains.kv_min);
      CHECK(kv <= config.gains.kv_max);
      CHECK(kp >= config.gains.kp_min);
      CHECK(kp <= config.gains.kp_max);
    }
  }
}

}  // namespace

TEST_CASE(
    "baselines: cmaes-ipop and xnes-ipop restart on convergence with a doubled population, "
    "spend exactly their budget, report their restarts, give the same files at 1 and 2 threads "
    "and after a stop and resume mid-restart") {
  // (algorithm, generations, the fewest restarts, the generation a stop comes after): cmaes
  // restarts at every step, so generation 3 is inside its run of restarts; xnes restarts at
  // step 56 (after the 55-generation window), so generation 60 is inside its second start.
  struct Case {
    const char* algorithm;
    std::int64_t generations;
    int min_restarts, stop_after;
  };
  for (const Case& c : {Case{"cmaes-ipop", 40, 2, 3}, Case{"xnes-ipop", 90, 1, 60}}) {
    const std::string algorithm = c.algorithm;
    const std::int64_t generations = c.generations;
    INFO("algorithm " << algorithm);
    Scratch scratch(fmt::format("restarts-{}", algorithm));
    const app::TuneConfig config = converging_config(algorithm, generations);
    const std::size_t budget = 8 * static_cast<std::size_t>(generations + 1);
    const fs::path one = scratch.path() / "one", two = scratch.path() / "two",
                   stopped = scratch.path() / "stopped";
    REQUIRE(run(config, one, 1) == 0);
    const nlohmann::json best = nlohmann::json::parse(text_of(one / "case1" / "best.json"));
    CHECK(best["evaluations"].get<std::size_t>() == budget);
    CHECK(check_history(one / "case1" / "history.csv", best["Ev"].get<double>()) == budget);
    const int restarts = std::stoi(best["baseline"]["restarts"].get<std::string>());
    CHECK(restarts >= c.min_restarts);
    // Doubled at each restart: the last start had 8 * 2^restarts points, or what the budget left
    // it. cmaes restarts at every step (8, then 16, 32, 64, 128; the fifth restart, 256, gets
    // the 80 that are left of 328); xnes restarts once, to 16, with budget to spare.
    const std::size_t last = std::stoul(best["baseline"]["last_population"].get<std::string>());
    CHECK(last <= (std::size_t{8} << restarts));
    CHECK(last == (algorithm == "cmaes-ipop" ? std::size_t{80} : std::size_t{16}));
    check_best_gains_in_box(one / "case1" / "history.csv", config);

    REQUIRE(run(config, two, 2) == 0);
    REQUIRE(run_stopped(config, stopped, 2, c.stop_after) == 130);
    REQUIRE(run(config, stopped, 2) == 0);
    const std::vector<std::string> files = files_under(one);
    CHECK(files == files_under(two));
    CHECK(files == files_under(stopped));
    for (const std::string& f : files) {
      if (!deterministic(f)) continue;
      INFO("file " << f);
      CHECK(text_of(one / f) == text_of(two / f));
      CHECK(text_of(one / f) == text_of(stopped / f));
    }
  }
}

namespace {

/// A cheap problem of 12 gains whose optimum lies beyond the upper corner of every box the test
/// gives (Kv 1e5, Kp 1e8), so an optimiser presses against the box; it counts every point it is
/// asked for and every one outside `box`. Thread-safe (atomic counters), as evaluate must be.
class BoxRecordingProblem final : public core::EvaluationProblem {
 public:
  explicit BoxRecordingProblem(const app::SearchBox& box) : box_(box) {}
  [[nodiscard]] std::size_t dimension() const override { return 12; }
  [[nodiscard]] std::unique_ptr<core::EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<core::EvaluationWorkspace>();
  }
  [[nodiscard]] core::EvaluationResult evaluate(std::span<const double> x,
                                                core::EvaluationWorkspace&) const override {
    points_.fetch_add(1, std::memory_order_relaxed);
    double cost = 0;
    bool outside = false;
    for (std::size_t i = 0; i < 12; ++i) {
      const std::array<double, 2>& b = i < 6 ? box_.kv : box_.kp;
      outside = outside || !(x[i] >= b[0] && x[i] <= b[1]);
      cost += std::pow(std::log(x[i] / (i < 6 ? 1e5 : 1e8)), 2);
    }
    if (outside) outside_.fetch_add(1, std::memory_order_relaxed);
    return {cost, false};
  }
  [[nodiscard]] std::size_t points() const { return points_.load(); }
  [[nodiscard]] std::size_t outside() const { return outside_.load(); }

 private:
  app::SearchBox box_;
  mutable std::atomic<std::size_t> points_{0}, outside_{0};
};

}  // namespace

TEST_CASE(
    "box: every arm given a box by give_search_box (pagmo arms, VSS off, confined, the recentred "
    "VSS-GA) evaluates no point outside it over a whole run, and searched_box names it") {
  app::register_pagmo_baselines();
  const app::SearchBox box{{1e3, 1e6}, {50, 5000}};
  struct Arm {
    std::string algorithm;
    bool vss = true;
    ga::NarrowingMode space = ga::NarrowingMode::Recentred;
  };
  for (const Arm& arm : {Arm{"vss-ga"}, Arm{"vss-ga", true, ga::NarrowingMode::Confined},
                         Arm{"vss-ga", false}, Arm{"sga"}, Arm{"de"}, Arm{"sade"}, Arm{"pso_gen"},
                         Arm{"cmaes"}, Arm{"xnes"}, Arm{"cmaes-ipop"}, Arm{"gaco"}}) {
    INFO("arm " << arm.algorithm << std::string(arm.vss ? "" : " VSS off")
                << std::string(arm.space == ga::NarrowingMode::Confined ? " confined" : ""));
    app::TuneConfig config;
    config.run.cases = {1};
    config.ga.algorithm = arm.algorithm;
    config.ga.population = 20;
    config.ga.generations = 60;
    config.vss.enabled = arm.vss;
    config.vss.space = arm.space;
    if (arm.algorithm == "vss-ga") {  // narrow soon and often, so the space moves
      config.vss.window_generations = 2;
      config.vss.narrowed_generations = 2;
      config.vss.relative_tolerance = 0.5;  // an improvement under 50 % counts as a stall
    }
    app::give_search_box(config, box, "test box");
    CHECK(app::searched_box(config) == box);
    const BoxRecordingProblem problem(box);
    core::BatchEvaluator evaluator(problem, 2);
    auto tuning = app::start_tuning_case(config, problem, evaluator, nullptr, "", {});
    while (!tuning->finished()) tuning->step({});
    CHECK(problem.points() > 0);
    CHECK(problem.outside() == 0);
    // The box given is the one searched: the best Kp6 left Table 1's box for the optimum beyond.
    CHECK(tuning->state().best.x[11] > 35000);
  }
}

TEST_CASE(
    "box: give_search_box refuses a box the recentred VSS-GA's start does not fit, limits or "
    "[gains] bounds already set, and a bad interval, naming the field") {
  const app::SearchBox wide{{1e3, 1e6}, {50, 5000}};
  const auto refusal = [](app::TuneConfig config, const app::SearchBox& box) -> std::string {
    try {
      app::give_search_box(config, box, "sweep.box");
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  app::TuneConfig recentred;
  CHECK(refusal(recentred, {{2000, 1e6}, {50, 5000}})
            .find("sweep.box: expected a box holding the space the recentred VSS-GA "
                  "starts from, [gains] Kp [1000, 35000] x Kv [50, 220]") != std::string::npos);
  app::TuneConfig limits = recentred;
  limits.vss.kp_limits = {1, 1e6};
  CHECK(refusal(limits, wide).find("vss.kp_limits = [1, 1000000]") != std::string::npos);
  app::TuneConfig off;
  off.vss.enabled = false;
  off.gains.kp_max = 50000;
  CHECK(refusal(off, wide).find("(the box replaces them)") != std::string::npos);
  CHECK(refusal(app::TuneConfig{}, {{1e6, 1e3}, {50, 5000}})
            .find("sweep.box.kp: expected [min, max] with 0 < min < max") != std::string::npos);
  // The recentred VSS-GA keeps Table 1's start and gets the box as its limits; VSS off gets it
  // as its space: two settings, one box.
  app::TuneConfig a, b;
  b.vss.enabled = false;
  app::give_search_box(a, wide, "x");
  app::give_search_box(b, wide, "x");
  CHECK(a.gains.kp_max == 35000);
  CHECK(a.vss.kp_limits == wide.kp);
  CHECK(b.gains.kp_max == 1e6);
  CHECK(app::searched_box(a) == app::searched_box(b));
}

TEST_CASE(
    "lockstep: pagmo runs that meet at a rendezvous (two cases each, one stopped and resumed) "
    "write the files of the runs alone, byte for byte, and did meet") {
  app::register_pagmo_baselines();
  Scratch scratch("lockstep");
  // The serial ones meet; pso_gen evaluates in batches of its own and never sits down.
  const std::vector<std::string> algorithms = {"de",        "sade",  "sga",
                                               "xnes-ipop", "cmaes", "pso_gen"};
  const auto config_of = [](const std::string& algorithm, std::uint64_t seed) {
    app::TuneConfig config = tiny_config(algorithm);
    config.ga.population = 10;
    config.ga.generations = 8;
    config.run.seed = seed;
    return config;
  };
  struct Run {
    app::TuneConfig config;
    fs::path alone, together;
  };
  std::vector<Run> runs;
  for (const std::string& algorithm : algorithms) {
    for (const std::uint64_t seed : {7, 8}) {
      const std::string name = fmt::format("{}-{}", algorithm, seed);
      runs.push_back({config_of(algorithm, seed), scratch.path() / "alone" / name,
                      scratch.path() / "together" / name});
      REQUIRE(run(runs.back().config, runs.back().alone, 1) == 0);
    }
  }
  core::EvaluationRendezvous rendezvous;
  const auto run_together = [&](const Run& r, std::optional<int> stop_after) {
    app::TuneRunOptions options;
    options.threads = 1;
    options.lanes = 2;  // SSE2: lanes on every x86-64 (the scalar path never sits down)
    options.quiet = true;
    options.rendezvous = &rendezvous;
    options.stop_after_generation = stop_after;
    return app::run_tuning(r.config, r.together, options);
  };
  std::vector<int> status(runs.size(), -1);
  {
    std::vector<std::jthread> threads;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      // The first run (de, seed 7) stops after generation 3 of case 1 while the others go on.
      threads.emplace_back([&, i] {
        status[i] = run_together(runs[i], i == 0 ? std::optional<int>{3} : std::nullopt);
      });
    }
  }
  CHECK(status[0] == 130);
  for (std::size_t i = 1; i < runs.size(); ++i) CHECK(status[i] == 0);
  CHECK(fs::exists(runs[0].together / "case1" / "checkpoint.vck"));
  CHECK(run_together(runs[0], std::nullopt) == 0);  // resumed, at the rendezvous alone
  // They met: more points than batches (10 runs of de, sade, sga, xnes, cmaes ask for single
  // points of the same two cases at the same time).
  CHECK(rendezvous.batches() > 0);
  CHECK(rendezvous.points() > rendezvous.batches());
  for (const Run& r : runs) {
    INFO("run " << r.alone.filename().string());
    const std::vector<std::string> files = files_under(r.alone);
    CHECK(files == files_under(r.together));
    for (const std::string& f : files) {
      if (!deterministic(f)) continue;
      INFO("file " << f);
      CHECK(text_of(r.alone / f) == text_of(r.together / f));
    }
  }
}

TEST_CASE("lockstep: the evaluation key names the function, not the optimiser") {
  app::TuneConfig base = tiny_config("de");
  const std::string key = app::evaluation_key(base, 1);
  app::TuneConfig other = base;
  other.ga.algorithm = "xnes";
  other.run.seed = 99;
  other.ga.population = 50;
  other.gains.kp_max = 1e6;
  other.vss.enabled = false;
  other.run.cases = {3, 1};
  CHECK(app::evaluation_key(other, 1) == key);
  CHECK(app::evaluation_key(base, 3) != key);
  app::TuneConfig friction = base;
  friction.simulation.friction = sim::FrictionMode::Viscous;
  CHECK(app::evaluation_key(friction, 1) != key);
  app::TuneConfig payload = base;
  payload.simulation.plant_payload_kg = 2.0;
  CHECK(app::evaluation_key(payload, 1) != key);
  app::TuneConfig plant = base;
  plant.simulation.servo.plant = sim::ServoPlant::Puma;
  CHECK(app::evaluation_key(plant, 1) != key);
}

TEST_CASE("lockstep: sweep --lockstep meets and writes the results of the sweep without it") {
  app::register_pagmo_baselines();
  Scratch scratch("lockstep-sweep");
  const std::string text =
      "[base.ga]\npopulation = 10\ngenerations = 4\n[base.trajectory]\ntotal_time_s = 0.5\n"
      "ramp_time_s = 0.125\n[base.simulation]\nlanes = 2\n[axes]\ncase = [1, 3]\n"
      "seed = [7, 8]\nalgorithm = [\"de\", \"sade\"]\n";
  const app::SweepPlan plan = app::parse_sweep(text, "lockstep.toml");
  REQUIRE(plan.runs.size() == 8);
  const auto sweep = [&](const fs::path& dir, bool lockstep, std::size_t jobs) {
    app::SweepOptions options;
    options.jobs = jobs;
    options.threads = 1;
    options.quiet = true;
    options.lockstep = lockstep;
    return app::run_sweep(plan, text, dir, options);
  };
  const app::SweepOutcome alone = sweep(scratch.path() / "alone", false, 2);
  const app::SweepOutcome together = sweep(scratch.path() / "together", true, 8);
  REQUIRE(alone.status == 0);
  REQUIRE(together.status == 0);
  CHECK(alone.lockstep_batches == 0);
  CHECK(together.lockstep_batches > 0);
  CHECK(together.lockstep_points > together.lockstep_batches);
  CHECK(text_of(scratch.path() / "alone" / "results_deterministic.csv") ==
        text_of(scratch.path() / "together" / "results_deterministic.csv"));
  // pso_gen and gaco evaluate their generations in batches: they never sit down.
  core::EvaluationRendezvous rendezvous;
  for (const char* algorithm : {"pso_gen", "gaco"}) {
    app::TuneRunOptions options;
    options.threads = 1;
    options.lanes = 2;
    options.quiet = true;
    options.rendezvous = &rendezvous;
    REQUIRE(app::run_tuning(resume_config(algorithm), scratch.path() / algorithm, options) == 0);
  }
  CHECK(rendezvous.points() == 0);
}
