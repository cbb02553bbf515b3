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
  const LanedProblem problem(0.5);
  EvaluationRendezvous rendezvous;
  const ContainedProblem failing(problem, 1e3), healthy(problem, 1e3);
  const RendezvousProblem a(rendezvous, "k", failing, 1), b(rendezvous, "k", healthy, 1);
  a.join();
  b.join();
  EvaluationResult ra, rb;
  {
    std::jthread ta([&] {
      auto ws = a.make_workspace();
      ra = a.evaluate(std::vector<double>{-1, 2}, *ws);  // NaN: the batch fails
    });
    std::jthread tb([&] {
      auto ws = b.make_workspace();
      rb = b.evaluate(std::vector<double>{0.3, 2}, *ws);
    });
  }
  CHECK(ra == EvaluationResult{1e3, true});
  CHECK(rb == EvaluationResult{0.5 + std::sin(0.3) * 2, false});
  CHECK(failing.failures() == 1);
  CHECK(healthy.failures() == 0);
  CHECK(rendezvous.batches() == 1);
}

TEST_CASE("rendezvous: a seat that leaves no longer holds up the others") {
  const LanedProblem problem(0.5);
  EvaluationRendezvous rendezvous;
  const ContainedProblem pa(problem, 1e3), pb(problem, 1e3);
  const RendezvousProblem idle(rendezvous, "k", pa, 1), busy(rendezvous, "k", pb, 1);
  idle.join();
  EvaluationResult r;
  std::jthread t([&] {
    auto ws = busy.make_workspace();
    r = busy.evaluate(std::vector<double>{0.2, 1}, *ws);  // waits for `idle` until it leaves
  });
  // Only once `busy` waits: a leave() that did not wake it would leave it waiting (a hang, which
  // ctest's timeout reports).
  while (rendezvous.waiting("k") == 0) std::this_thread::yield();
  idle.leave();
  t.join();
  CHECK(r == EvaluationResult{0.5 + std::sin(0.2), false});
  idle.leave();  // idempotent
}

TEST_CASE("rendezvous: a run's own batch gives up its seat; a second caller evaluates alone") {
  const LanedProblem problem(0.5);
  EvaluationRendezvous rendezvous;
  const ContainedProblem pa(problem, 1e3), pb(problem, 1e3);
  const RendezvousProblem restarting(rendezvous, "k", pa, 1), other(rendezvous, "k", pb, 1);
  restarting.join();
  other.join();
  // `restarting` evaluates a batch of its own (as an IPOP restart does): `other` must not wait
  // for it meanwhile, so its evaluate returns even though `restarting` never asks for a point.
  auto ws = restarting.make_workspace();
  const std::vector<double> four = {0.1, 1, 0.2, 1, 0.3, 1, 0.4, 1};
  std::vector<EvaluationResult> out(4);
  restarting.evaluate_batch(four, out, *ws);
  CHECK(out[2] == EvaluationResult{0.5 + std::sin(0.3), false});
  auto other_ws = other.make_workspace();
  CHECK(other.evaluate(std::vector<double>{0.2, 1}, *other_ws) ==
        EvaluationResult{0.5 + std::sin(0.2), false});
  // A second evaluate while the first one waits at the table goes to the own problem directly.
  const RendezvousProblem held(rendezvous, "h", pa, 1), holder(rendezvous, "h", pb, 1);
  holder.join();  // never asks: `held`'s first evaluate waits until it leaves
  EvaluationResult first;
  std::jthread t([&] {
    auto tws = held.make_workspace();
    first = held.evaluate(std::vector<double>{0.6, 1}, *tws);
  });
  while (rendezvous.waiting("h") == 0) std::this_thread::yield();
  auto second_ws = held.make_workspace();
  CHECK(held.evaluate(std::vector<double>{0.7, 2}, *second_ws) ==
        EvaluationResult{0.5 + std::sin(0.7) * 2, false});
  holder.leave();
  t.join();
  CHECK(first == EvaluationResult{0.5 + std::sin(0.6), false});
}
