// Lock-step evaluation: runs that ask for one point at a time get the results they would get
// alone, in batches whose sizes follow from who is seated, failures contained by their own run.
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "vssga/core/contained_problem.hpp"
#include "vssga/core/evaluation_rendezvous.hpp"

namespace {

using namespace vssga::core;

/// Cost offset + sin(x0) x1 (NaN where x0 = -1), four points a batch, each computed as alone.
class LanedProblem final : public EvaluationProblem {
 public:
  explicit LanedProblem(double offset) : offset_(offset) {}
  std::size_t dimension() const override { return 2; }
  std::unique_ptr<EvaluationWorkspace> make_workspace() const override {
    return std::make_unique<EvaluationWorkspace>();
  }
  std::size_t batch_width() const override { return 4; }
  EvaluationResult evaluate(std::span<const double> x, EvaluationWorkspace&) const override {
    if (x[0] == -1) return {std::numeric_limits<double>::quiet_NaN(), false};
    return {offset_ + std::sin(x[0]) * x[1], x[1] > 5};
  }

 private:
  double offset_;
};

std::vector<double> point(std::size_t run, std::size_t k) {
  return {0.1 * static_cast<double>(run) + 0.01 * static_cast<double>(k),
          static_cast<double>((run + k) % 7)};
}

/// `counts[r]` single evaluations by run r in its own thread, each seat taken before any
/// thread starts; every result checked against the problem's own evaluate.
void run_in_lock_step(EvaluationRendezvous& rendezvous, const std::vector<std::size_t>& counts,
                      const EvaluationProblem& problem, const char* key) {
  std::vector<std::unique_ptr<ContainedProblem>> contained;
  std::vector<std::unique_ptr<RendezvousProblem>> seats;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    contained.push_back(std::make_unique<ContainedProblem>(problem, 1e3));
    seats.push_back(std::make_unique<RendezvousProblem>(rendezvous, key, *contained[r], 1));
    seats[r]->join();
  }
  std::vector<int> wrong(counts.size(), 0);
  {
    std::vector<std::jthread> threads;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      threads.emplace_back([&, r] {
        auto ws = seats[r]->make_workspace();
        auto own_ws = problem.make_workspace();
        for (std::size_t k = 0; k < counts[r]; ++k) {
          const std::vector<double> x = point(r, k);
          if (!(seats[r]->evaluate(x, *ws) == problem.evaluate(x, *own_ws))) ++wrong[r];
        }
        seats[r]->leave();
      });
    }
  }
  for (std::size_t r = 0; r < counts.size(); ++r) CHECK(wrong[r] == 0);
}

/// Two runs, a and b, each with its own contained problem, seated at the table "k".
struct TwoSeats {
  LanedProblem problem{0.5};
  EvaluationRendezvous rendezvous;
  ContainedProblem own_a{problem, 1e3}, own_b{problem, 1e3};
  RendezvousProblem a{rendezvous, "k", own_a, 1}, b{rendezvous, "k", own_b, 1};
  TwoSeats() {
    a.join();
    b.join();
  }
};

}  // namespace

TEST_CASE("rendezvous: the runs' points are evaluated together, each result as alone") {
  const LanedProblem problem(0.5);
  EvaluationRendezvous rendezvous;
  // Seated from the start, the runs meet at every point until each leaves: batch k holds the
  // runs with more than k points, so there are 40 batches (the longest run) of 5 + 12 + 40 +
  // 40 + 1 + 23 points.
  run_in_lock_step(rendezvous, {5, 12, 40, 40, 1, 23}, problem, "a");
  CHECK(rendezvous.points() == 121);
  CHECK(rendezvous.batches() == 40);
}

TEST_CASE("rendezvous: two keys never share a batch") {
  const LanedProblem first(0.5), second(-3.0);
  EvaluationRendezvous rendezvous;
  std::jthread other([&] { run_in_lock_step(rendezvous, {7, 9, 3}, second, "second"); });
  run_in_lock_step(rendezvous, {4, 11}, first, "first");
  other.join();
  // Results are checked against each problem's own; the batches of each key as if alone.
  CHECK(rendezvous.points() == 7 + 9 + 3 + 4 + 11);
  CHECK(rendezvous.batches() == 9 + 11);
}

TEST_CASE("rendezvous: a failing point is contained by its own run, the others keep theirs") {
  TwoSeats seats;
  EvaluationResult ra, rb;
  {
    std::jthread ta([&] {
      auto ws = seats.a.make_workspace();
      ra = seats.a.evaluate(std::vector<double>{-1, 2}, *ws);  // NaN: the batch fails
    });
    std::jthread tb([&] {
      auto ws = seats.b.make_workspace();
      rb = seats.b.evaluate(std::vector<double>{0.3, 2}, *ws);
    });
  }
  CHECK(ra == EvaluationResult{1e3, true});
  CHECK(rb == EvaluationResult{0.5 + std::sin(0.3) * 2, false});
  CHECK(seats.own_a.failures() == 1);
  CHECK(seats.own_b.failures() == 0);
  CHECK(seats.rendezvous.batches() == 1);
}

TEST_CASE("rendezvous: a seat that leaves no longer holds up the others") {
  TwoSeats seats;  // a stays idle
  EvaluationResult r;
  std::jthread t([&] {
    auto ws = seats.b.make_workspace();
    r = seats.b.evaluate(std::vector<double>{0.2, 1}, *ws);  // waits for a until it leaves
  });
  // Only once b waits: a leave() that did not wake it would leave it waiting (a hang, which
  // ctest's timeout reports).
  while (seats.rendezvous.waiting("k") == 0) std::this_thread::yield();
  seats.a.leave();
  t.join();
  CHECK(r == EvaluationResult{0.5 + std::sin(0.2), false});
  seats.a.leave();  // idempotent
}

TEST_CASE("rendezvous: a run's own batch gives up its seat; a second caller evaluates alone") {
  {
    TwoSeats seats;
    // a evaluates a batch of its own (as an IPOP restart does): b must not wait for it
    // meanwhile, so its evaluate returns (on this thread) though a never asks for a point.
    auto ws = seats.a.make_workspace();
    const std::vector<double> four = {0.1, 1, 0.2, 1, 0.3, 1, 0.4, 1};
    std::vector<EvaluationResult> out(4);
    seats.a.evaluate_batch(four, out, *ws);
    CHECK(out[2] == EvaluationResult{0.5 + std::sin(0.3), false});
    auto b_ws = seats.b.make_workspace();
    CHECK(seats.b.evaluate(std::vector<double>{0.2, 1}, *b_ws) ==
          EvaluationResult{0.5 + std::sin(0.2), false});
  }
  // A second evaluate while the first one waits at the table goes to the own problem directly.
  TwoSeats seats;  // b never asks: a's first evaluate waits until b leaves
  EvaluationResult first;
  std::jthread t([&] {
    auto ws = seats.a.make_workspace();
    first = seats.a.evaluate(std::vector<double>{0.6, 1}, *ws);
  });
  while (seats.rendezvous.waiting("k") == 0) std::this_thread::yield();
  auto second_ws = seats.a.make_workspace();
  CHECK(seats.a.evaluate(std::vector<double>{0.7, 2}, *second_ws) ==
        EvaluationResult{0.5 + std::sin(0.7) * 2, false});
  seats.b.leave();
  t.join();
  CHECK(first == EvaluationResult{0.5 + std::sin(0.6), false});
}
