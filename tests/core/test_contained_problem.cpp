// Fault containment: an evaluation that throws or returns NaN becomes a counted penalty,
// reported once with its point, identically for every thread count.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <new>
#include <stdexcept>
#include <vector>

#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/contained_problem.hpp"
#include "vssga/core/error.hpp"

namespace {

using namespace vssga::core;

/// x[0] decides: 1 throws, 2 returns NaN, 3 returns inf, 4 throws bad_alloc, 5 throws a
/// non-std exception; anything else costs x[0] + x[1].
class FaultyProblem final : public EvaluationProblem {
 public:
  std::size_t dimension() const override { return 2; }
  std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<EvaluationWorkspace>();
  }
  EvaluationResult evaluate(std::span<const double> x, EvaluationWorkspace&) const override {
    if (x[0] == 1) throw std::runtime_error("the simulator gave up");
    if (x[0] == 2) return {std::numeric_limits<double>::quiet_NaN(), false};
    if (x[0] == 3) return {INFINITY, false};
    if (x[0] == 4) throw std::bad_alloc();
    if (x[0] == 5) throw 42;
    return {x[0] + x[1], false};
  }
};

}  // namespace

TEST_CASE("contained problem: throw, NaN and inf become the penalty, counted, reported once") {
  const FaultyProblem faulty;
  std::vector<EvaluationFailure> reports;
  const ContainedProblem problem(faulty, 1000.0,
                                 [&](const EvaluationFailure& f) { reports.push_back(f); });
  auto ws = problem.make_workspace();
  CHECK(problem.evaluate(std::vector<double>{7, 1}, *ws) == EvaluationResult{8, false});
  CHECK(problem.failures() == 0);
  CHECK(problem.evaluate(std::vector<double>{1, 0.5}, *ws) == EvaluationResult{1000, true});
  CHECK(problem.evaluate(std::vector<double>{2, 0}, *ws) == EvaluationResult{1000, true});
  CHECK(problem.evaluate(std::vector<double>{3, 0}, *ws) == EvaluationResult{1000, true});
  CHECK(problem.failures() == 3);
  REQUIRE(reports.size() == 1);
  CHECK(reports[0].x == std::vector<double>{1, 0.5});
  CHECK(reports[0].cause == "the simulator gave up");
}

TEST_CASE("contained problem: out of memory and non-std exceptions are not penalised") {
  const FaultyProblem faulty;
  const ContainedProblem problem(faulty, 1.0);
  auto ws = problem.make_workspace();
  CHECK_THROWS_AS((void)problem.evaluate(std::vector<double>{4, 0}, *ws), std::bad_alloc);
  CHECK_THROWS_AS((void)problem.evaluate(std::vector<double>{5, 0}, *ws), int);
  CHECK(problem.failures() == 0);
}

TEST_CASE(
    "contained problem: a NaN report names the value, and a throwing reporter changes nothing") {
  const FaultyProblem faulty;
  std::string cause;
  const ContainedProblem problem(faulty, 5.0, [&](const EvaluationFailure& f) {
    cause = f.cause;
    throw std::runtime_error("the logger is broken");
  });
  auto ws = problem.make_workspace();
  CHECK(problem.evaluate(std::vector<double>{2, 0}, *ws) == EvaluationResult{5, true});
  CHECK(cause == "non-finite cost (nan)");
  CHECK_THROWS_WITH_AS(ContainedProblem(faulty, std::nan("")),
                       "penalty: expected a finite cost, found nan", InputError);
}

TEST_CASE(
    "contained problem: in a parallel batch, failures are contained and results do not depend "
    "on the thread count") {
  const FaultyProblem faulty;
  std::vector<double> points;
  for (int i = 0; i < 200; ++i) {
    points.push_back(i % 7 == 0 ? 1.0 : i % 11 == 0 ? 2.0 : 10.0 + i);
    points.push_back(0.25 * i);
  }
  std::vector<std::vector<EvaluationResult>> outputs;
  for (const std::size_t threads : {1, 2, 4}) {
    std::atomic<int> reports{0};
    const ContainedProblem problem(faulty, 99.0, [&](const EvaluationFailure&) { ++reports; });
    BatchEvaluator evaluator(problem, threads);
    std::vector<EvaluationResult> out(200);
    evaluator.evaluate(points, out);
    CHECK(problem.failures() == 29 + 16);  // multiples of 7 (29), of 11 but not 7 (16)
    CHECK(reports.load() == 1);
    outputs.push_back(out);
  }
  CHECK(outputs[0] == outputs[1]);
  CHECK(outputs[0] == outputs[2]);
  CHECK(outputs[0][7] == EvaluationResult{99, true});
  CHECK(outputs[0][11] == EvaluationResult{99, true});
  CHECK(outputs[0][1] == EvaluationResult{11.25, false});
}

namespace {

/// FaultyProblem four points at a time; one failing point fails the whole batch call.
class BatchedFaultyProblem final : public EvaluationProblem {
 public:
  std::size_t dimension() const override { return 2; }
  std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<EvaluationWorkspace>();
  }
  EvaluationResult evaluate(std::span<const double> x, EvaluationWorkspace& ws) const override {
    return inner.evaluate(x, ws);
  }
  std::size_t batch_width() const override { return 4; }
  void evaluate_batch(std::span<const double> points, std::span<EvaluationResult> out,
                      EvaluationWorkspace& ws) const override {
    if (points.size() != 8) throw std::logic_error("not padded to four points");
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = inner.evaluate(points.subspan(2 * i, 2), ws);
  }
  FaultyProblem inner;
};

}  // namespace

TEST_CASE("contained problem: a batched problem's failing points are contained one by one") {
  const BatchedFaultyProblem inner;
  const ContainedProblem problem(inner, 1e3);
  CHECK(problem.batch_width() == 4);
  // Items 0..9; item 2 throws (x0 = 1), item 6 is NaN (x0 = 2), item 9 is inf (x0 = 3).
  std::vector<double> points;
  for (int i = 0; i < 10; ++i) {
    points.push_back(i == 2 ? 1 : i == 6 ? 2 : i == 9 ? 3 : 10 + i);
    points.push_back(0.5);
  }
  for (const std::size_t threads : {1, 2}) {
    CAPTURE(threads);
    BatchEvaluator evaluator(problem, threads);
    std::vector<EvaluationResult> out(10);
    evaluator.evaluate(points, out);
    for (int i = 0; i < 10; ++i) {
      CAPTURE(i);
      if (i == 2 || i == 6 || i == 9) {
        CHECK(out[static_cast<std::size_t>(i)] == EvaluationResult{1e3, true});
      } else {
        CHECK(out[static_cast<std::size_t>(i)] == EvaluationResult{10.0 + i + 0.5, false});
      }
    }
  }
  CHECK(problem.failures() == 6);  // three per evaluation (padding not counted), two of them
}
