// What a tuning run says when an evaluation fails: the first failure of a case is logged as an
// error with the case, the gains and the cause (vssga tune and Python's tune(out=None) share
// the handler); the evaluation itself becomes the penalty.
#include <doctest/doctest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <array>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vssga/app/tune/gain_tuning_problem.hpp"
#include "vssga/core/contained_problem.hpp"

namespace {

/// Twelve gains whose evaluation always throws.
class ThrowingProblem final : public vssga::core::EvaluationProblem {
 public:
  [[nodiscard]] std::size_t dimension() const override { return 12; }
  [[nodiscard]] std::unique_ptr<vssga::core::EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<vssga::core::EvaluationWorkspace>();
  }
  [[nodiscard]] vssga::core::EvaluationResult evaluate(
      std::span<const double>, vssga::core::EvaluationWorkspace&) const override {
    throw std::runtime_error("the simulator refused");
  }
};

}  // namespace

TEST_CASE("failure log: the first failed evaluation of a case is logged once with its gains") {
  std::ostringstream out;
  const auto previous = spdlog::default_logger();
  auto logger = std::make_shared<spdlog::logger>(
      "failure-log-test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  logger->set_pattern("%l: %v");
  spdlog::set_default_logger(logger);

  const ThrowingProblem inner;
  const vssga::core::ContainedProblem problem(inner, 1000.0, vssga::app::log_first_failure(3));
  const auto ws = problem.make_workspace();
  const std::array<double, 12> x{1, 2, 3, 4, 5, 6, 10, 20, 30, 40, 50, 60};
  for (int i = 0; i < 3; ++i) {
    const vssga::core::EvaluationResult r = problem.evaluate(x, *ws);
    CHECK(r.cost == 1000.0);
    CHECK(r.penalized);
  }
  spdlog::set_default_logger(previous);

  CHECK(problem.failures() == 3);
  CHECK(out.str() ==
        "error: case 3: an evaluation failed and was given the penalty (further failures are "
        "counted, not logged): Kv = [1, 2, 3, 4, 5, 6], Kp = [10, 20, 30, 40, 50, 60]: the "
        "simulator refused\n");
}
