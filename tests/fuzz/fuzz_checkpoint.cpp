#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_targets.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"
#include "vssga/ga/genetic_algorithm.hpp"

namespace vssga::fuzz {
namespace {

/// A cheap stand-in for the simulator (the fuzzer needs thousands of runs a second): the GA
/// cannot tell, it only sees costs.
class Sphere final : public core::EvaluationProblem {
 public:
  [[nodiscard]] std::size_t dimension() const override { return 12; }
  [[nodiscard]] std::unique_ptr<core::EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<core::EvaluationWorkspace>();
  }
  [[nodiscard]] core::EvaluationResult evaluate(std::span<const double> x,
                                                core::EvaluationWorkspace&) const override {
    double cost = 0;
    for (const double v : x) cost += (v - 100) * (v - 100) * 1e-6;
    return {cost, false};
  }
};

struct Setup {
  app::TuneConfig config;
  std::string hash;
  Sphere problem;
  core::BatchEvaluator evaluator{problem, 1};
  ga::GeneticAlgorithm algorithm;

  explicit Setup(app::TuneConfig c)
      : config(std::move(c)),
        hash(app::config_hash(config)),
        algorithm(app::make_ga_config(config), problem, evaluator) {}
};

const Setup& setup() {
  static const Setup instance = [] {
    std::ifstream in(VSSGA_FUZZ_DIR "/checkpoint_config.toml");
    std::ostringstream text;
    text << in.rdbuf();
    return Setup(app::parse_tune_config(text.str(), "checkpoint_config.toml"));
  }();
  return instance;
}

}  // namespace

int checkpoint(const std::uint8_t* data, std::size_t size) {
  const Setup& s = setup();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  // Most mutations of a whole file only meet the checksum; handing the fuzzer the state line
  // behind a valid header lets it reach the state parser and the GA.
  const std::string text = input.starts_with("{\"checksum\"")
                               ? std::string(input)
                               : app::checkpoint_file_text(input, {s.hash, 1});
  ga::GaState state;
  try {
    state = app::parse_checkpoint(text, "fuzz.vck", {s.hash, 1});
  } catch (const core::InputError&) {
    return 0;
  } catch (const std::exception& e) {
    fail("checkpoint", e.what());
  }
  // What a resume does next (tune_runner): check the state, then continue the run.
  try {
    s.algorithm.check_compatible(state);
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::exception& e) {
    fail("checkpoint", e.what());
  }
  try {
    ga::GaState copy = state;
    if (!s.algorithm.finished(copy)) s.algorithm.step(copy);
  } catch (const core::InputError&) {
    // e.g. a best point outside the space that VSS cannot narrow around: refused, named.
  } catch (const std::exception& e) {
    fail("checkpoint", e.what());
  }
  return 0;
}

}  // namespace vssga::fuzz
