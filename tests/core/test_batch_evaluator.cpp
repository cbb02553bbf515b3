#include <doctest/doctest.h>
#include <fmt/format.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "vssga/core/batch_evaluator.hpp"
#include "vssga/core/error.hpp"

using namespace vssga::core;

namespace {

struct ScratchWorkspace : EvaluationWorkspace {
  std::vector<double> scratch;
  std::atomic<bool> in_use{false};
};

/// A cost that depends only on x, computed through workspace scratch that it deliberately
/// leaves dirty. It throws if its workspace is used by two calls at once (a sharing bug in the
/// evaluator), and on request for chosen items (x[0] == failing value).
class SyntheticProblem : public EvaluationProblem {
 public:
  static constexpr std::size_t kDim = 3;

  [[nodiscard]] std::size_t dimension() const override { return kDim; }
  [[nodiscard]] std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    ++workspaces_made;
    auto ws = std::make_unique<ScratchWorkspace>();
    ws->scratch.assign(64, 0.0);
    return ws;
  }
  [[nodiscard]] EvaluationResult evaluate(std::span<const double> x,
                                          EvaluationWorkspace& base) const override {
    auto& ws = dynamic_cast<ScratchWorkspace&>(base);
    if (ws.in_use.exchange(true)) throw std::logic_error("workspace shared between calls");
    struct Release {
      std::atomic<bool>& flag;
      ~Release() { flag.store(false); }
    } release{ws.in_use};

    if (x[0] == fail_at) throw std::runtime_error("boom at " + std::to_string(int(x[0])));
    if (x[0] == throw_int_at) throw 42;
    if (x[0] == nan_at) return EvaluationResult{std::nan(""), false};
    // Overwrite every scratch slot before reading it, so leftovers cannot leak into the cost.
    for (std::size_t k = 0; k < ws.scratch.size(); ++k) {
      ws.scratch[k] = std::sin(x[k % kDim] * static_cast<double>(k + 1)) + x[0] * 1e-3;
    }
    double cost = 0.0;
    for (const double v : ws.scratch) cost += v * v;
    return EvaluationResult{cost, x[1] > 0.9};
  }

  double fail_at = -1.0;
  double throw_int_at = -1.0;
  double nan_at = -1.0;
  mutable std::atomic<int> workspaces_made{0};
};

std::vector<double> make_points(std::size_t count, double salt = 0.0) {
  std::vector<double> points;
  for (std::size_t i = 0; i < count; ++i) {
    points.push_back(static_cast<double>(i));  // x[0] = item index, to aim failures
    points.push_back(std::fmod(0.37 * static_cast<double>(i) + salt, 1.0));
    points.push_back(1.0 / (1.0 + static_cast<double>(i)) + salt);
  }
  return points;
}

std::vector<EvaluationResult> serial_reference(const SyntheticProblem& problem,
                                               const std::vector<double>& points) {
  auto ws = problem.make_workspace();
  std::vector<EvaluationResult> out;
  for (std::size_t i = 0; i * 3 < points.size(); ++i) {
    out.push_back(problem.evaluate(std::span(points).subspan(i * 3, 3), *ws));
  }
  return out;
}

bool bit_identical(const std::vector<EvaluationResult>& a, const std::vector<EvaluationResult>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i].cost) != std::bit_cast<std::uint64_t>(b[i].cost) ||
        a[i].penalized != b[i].penalized) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("BatchEvaluator results are in input order and bit-identical for 1, 2 and 4 threads") {
  SyntheticProblem problem;
  const auto points = make_points(257);
  const auto expected = serial_reference(problem, points);
  for (const std::size_t threads : {1, 2, 4}) {
    CAPTURE(threads);
    BatchEvaluator evaluator(problem, threads);
    std::vector<EvaluationResult> out(257);
    evaluator.evaluate(points, out);
    CHECK(bit_identical(out, expected));
  }
}

TEST_CASE("BatchEvaluator makes one workspace per thread, and dirty reuse changes nothing") {
  SyntheticProblem problem;
  BatchEvaluator evaluator(problem, 2);
  CHECK(problem.workspaces_made == 2);
  CHECK(evaluator.thread_count() == 2);

  const auto a = make_points(100);
  const auto b = make_points(100, 0.25);
  std::vector<EvaluationResult> first(100);
  std::vector<EvaluationResult> other(100);
  std::vector<EvaluationResult> again(100);
  evaluator.evaluate(a, first);
  evaluator.evaluate(b, other);  // leaves the workspaces dirty with b's scratch
  evaluator.evaluate(a, again);
  CHECK(bit_identical(first, again));
  CHECK_FALSE(bit_identical(first, other));
  CHECK(problem.workspaces_made == 2);  // none made per batch
}

TEST_CASE("BatchEvaluator reports the failing item's index, values and message, then works") {
  for (const std::size_t threads : {1, 2, 4}) {
    CAPTURE(threads);
    SyntheticProblem problem;
    problem.fail_at = 17.0;
    BatchEvaluator evaluator(problem, threads);
    const auto points = make_points(64);
    std::vector<EvaluationResult> out(64);
    try {
      evaluator.evaluate(points, out);
      FAIL("no exception");
    } catch (const BatchEvaluationError& e) {
      CHECK(e.index() == 17);
      CHECK(e.point() == std::vector<double>(points.begin() + 51, points.begin() + 54));
      CHECK(e.cause() == "boom at 17");
      CHECK(std::string(e.what()) ==
            fmt::format("evaluation of item 17 (x = [17, {}, {}]) failed: boom at 17", points[52],
                        points[53]));
    }

    problem.fail_at = -1.0;
    evaluator.evaluate(points, out);
    CHECK(bit_identical(out, serial_reference(problem, points)));
  }
}

TEST_CASE("BatchEvaluator reports one of several failing items, by its own message") {
  SyntheticProblem problem;
  problem.fail_at = 30.0;
  problem.throw_int_at = 70.0;
  BatchEvaluator evaluator(problem, 4);
  const auto points = make_points(100);
  std::vector<EvaluationResult> out(100);
  try {
    evaluator.evaluate(points, out);
    FAIL("no exception");
  } catch (const BatchEvaluationError& e) {
    REQUIRE((e.index() == 30 || e.index() == 70));
    CHECK(e.cause() == (e.index() == 30 ? "boom at 30" : "unknown exception"));
  }
}

TEST_CASE("BatchEvaluator turns a non-finite cost into an error") {
  SyntheticProblem problem;
  problem.nan_at = 3.0;
  BatchEvaluator evaluator(problem, 2);
  const auto points = make_points(8);
  std::vector<EvaluationResult> out(8);
  CHECK_THROWS_WITH_AS(evaluator.evaluate(points, out),
                       doctest::Contains("failed: the problem returned a non-finite cost (nan)"),
                       BatchEvaluationError);
}

TEST_CASE("BatchEvaluator rejects bad arguments with clear messages") {
  SyntheticProblem problem;
  CHECK_THROWS_WITH_AS(BatchEvaluator(problem, 0), "threads: expected 1 to 4096, found 0",
                       InputError);
  BatchEvaluator evaluator(problem, 1);
  const std::vector<double> points(7);
  std::vector<EvaluationResult> out(3);
  CHECK_THROWS_WITH_AS(
      evaluator.evaluate(points, out),
      "BatchEvaluator::evaluate: expected 9 values (3 points of dimension 3), found 7",
      std::invalid_argument);
  std::vector<EvaluationResult> none;
  CHECK_NOTHROW(evaluator.evaluate({}, none));
}

TEST_CASE("default_thread_count is at least 1") {
  CHECK(default_thread_count() >= 1);
}

namespace {

/// SyntheticProblem evaluated `width` points at a time: its batch must always get `width`
/// points (the evaluator pads the last chunk with copies of its last point) and be asked for
/// the real ones only; a batch with a failing point throws as a whole, as a SIMD batch would.
class BatchedProblem : public SyntheticProblem {
 public:
  explicit BatchedProblem(std::size_t width) : width_(width) {}
  [[nodiscard]] std::size_t batch_width() const override { return width_; }
  void evaluate_batch(std::span<const double> points, std::span<EvaluationResult> out,
                      EvaluationWorkspace& ws) const override {
    if (out.empty() || out.size() > width_ || points.size() != width_ * kDim) {
      throw std::logic_error("a chunk of " + std::to_string(points.size()) + " values");
    }
    // Padding: copies of the last real point.
    for (std::size_t k = out.size(); k < width_; ++k) {
      for (std::size_t d = 0; d < kDim; ++d) {
        if (points[k * kDim + d] != points[(out.size() - 1) * kDim + d]) {
          throw std::logic_error("padding is not the last point");
        }
      }
    }
    ++batches;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (points[k * kDim] == fail_at) throw std::runtime_error("the batch failed");
    }
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k] = evaluate(points.subspan(k * kDim, kDim), ws);
    }
  }
  mutable std::atomic<int> batches{0};

 private:
  std::size_t width_;
};

}  // namespace

TEST_CASE("BatchEvaluator hands chunks of the batch width, pads the last, results by index") {
  for (const std::size_t width : {1, 3, 8}) {
    for (const std::size_t count : {1, 2, 7, 8, 9, 16, 100, 257}) {
      BatchedProblem problem(width);
      const auto points = make_points(count, 0.125);
      const auto expected = serial_reference(problem, points);
      for (const std::size_t threads : {1, 2, 4}) {
        CAPTURE(width);
        CAPTURE(count);
        CAPTURE(threads);
        problem.batches = 0;
        BatchEvaluator evaluator(problem, threads);
        std::vector<EvaluationResult> out(count);
        evaluator.evaluate(points, out);
        CHECK(bit_identical(out, expected));
        if (width > 1) CHECK(problem.batches == static_cast<int>((count + width - 1) / width));
      }
    }
  }
}

TEST_CASE("BatchEvaluator names the failing item inside a failing chunk") {
  for (const std::size_t threads : {1, 2}) {
    CAPTURE(threads);
    BatchedProblem problem(8);
    problem.fail_at = 21.0;  // item 21: the sixth of chunk 2
    BatchEvaluator evaluator(problem, threads);
    const auto points = make_points(30);
    std::vector<EvaluationResult> out(30);
    try {
      evaluator.evaluate(points, out);
      FAIL("no exception");
    } catch (const BatchEvaluationError& e) {
      CHECK(e.index() == 21);
      CHECK(e.cause() == "boom at 21");  // evaluate()'s own message, from the item alone
    }
    problem.fail_at = -1.0;
    problem.nan_at = 29.0;  // in the padded last chunk
    try {
      evaluator.evaluate(points, out);
      FAIL("no exception");
    } catch (const BatchEvaluationError& e) {
      CHECK(e.index() == 29);
      CHECK(e.cause() == "the problem returned a non-finite cost (nan)");
    }
    problem.nan_at = -1.0;
    evaluator.evaluate(points, out);
    CHECK(bit_identical(out, serial_reference(problem, points)));
  }
}

TEST_CASE("BatchEvaluator refuses a batch width of 0") {
  BatchedProblem problem(0);
  CHECK_THROWS_WITH_AS(BatchEvaluator(problem, 1),
                       "BatchEvaluator: batch_width() returned 0, expected 1 to 1024",
                       std::invalid_argument);
}

namespace {

/// BatchedProblem that counts its evaluations and sets a stop flag at the `stop_at`-th: a
/// stop request that arrives while the batch runs.
class StoppingProblem : public BatchedProblem {
 public:
  StoppingProblem(std::size_t width, std::atomic<bool>& flag, int stop_at)
      : BatchedProblem(width), flag_(&flag), stop_at_(stop_at) {}
  [[nodiscard]] EvaluationResult evaluate(std::span<const double> x,
                                          EvaluationWorkspace& ws) const override {
    if (++evaluations == stop_at_) flag_->store(true);
    return SyntheticProblem::evaluate(x, ws);
  }
  mutable std::atomic<int> evaluations{0};

 private:
  std::atomic<bool>* flag_;
  int stop_at_;
};

}  // namespace

TEST_CASE("BatchEvaluator polls its stop flag between chunks: a stop costs one chunk a thread") {
  for (const std::size_t width : {1, 3}) {
    for (const std::size_t threads : {1, 2, 4}) {
      CAPTURE(width);
      CAPTURE(threads);
      std::atomic<bool> flag{false};
      StoppingProblem problem(width, flag, 5);
      BatchEvaluator evaluator(problem, threads);
      evaluator.stop_when(&flag);
      const auto points = make_points(300);
      std::vector<EvaluationResult> out(300);
      CHECK_THROWS_AS(evaluator.evaluate(points, out), BatchStopped);
      // The chunk that set the flag, and at most one more chunk per thread begun before it.
      CHECK(problem.evaluations <= static_cast<int>(5 + (threads + 1) * width));
      // Still set: the next batch stops before it starts; cleared, it runs to the same bits.
      problem.evaluations = 0;
      CHECK_THROWS_AS(evaluator.evaluate(points, out), BatchStopped);
      CHECK(problem.evaluations == 0);
      flag.store(false);
      problem.evaluations = 1000;  // past stop_at: it does not set the flag again
      evaluator.evaluate(points, out);
      CHECK(bit_identical(out, serial_reference(problem, points)));
    }
  }
}

TEST_CASE("BatchEvaluator: a stop flag that is never set changes no result of a batch") {
  SyntheticProblem problem;
  const auto points = make_points(257);
  const auto expected = serial_reference(problem, points);
  std::atomic<bool> flag{false};
  for (const std::size_t threads : {1, 2, 4}) {
    CAPTURE(threads);
    BatchEvaluator evaluator(problem, threads);
    evaluator.stop_when(&flag);
    std::vector<EvaluationResult> out(257);
    evaluator.evaluate(points, out);
    CHECK(bit_identical(out, expected));
    evaluator.stop_when(nullptr);
    evaluator.evaluate(points, out);
    CHECK(bit_identical(out, expected));
  }
}
