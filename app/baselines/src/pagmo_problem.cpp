#include "pagmo_problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <string_view>

namespace vssga::app::pagmo_adapter {

void Context::reserve(std::size_t n) const {
  if (n > limit - std::min(limit, evaluations)) throw BudgetReached();
}

void Context::hash_point(std::span<const double> x) {
  for (const double v : x) {
    std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    char bytes[8];
    for (char& b : bytes) {  // little-endian, whatever the machine
      b = static_cast<char>(bits & 0xff);
      bits >>= 8;
    }
    points_hash = fnv1a_64(std::string_view(bytes, sizeof bytes), points_hash);
  }
}

std::span<const double> Context::replay(std::size_t n) {
  if (n > replay_end - replayed) {
    throw std::invalid_argument(fmt::format(
        "the replay of pagmo's run asked for more than the {} evaluations the checkpoint "
        "saved (another pagmo build, or edited costs)",
        replay_end));
  }
  evaluations += n;
  replayed += n;
  return std::span<const double>(costs).subspan(replayed - n, n);
}

void Context::record(std::span<const double> x, const core::EvaluationResult& r) {
  ++evaluations;
  if (r.penalized) ++penalized;
  costs.push_back(r.cost);
  if (!has_best || r.cost < best.result.cost) {
    best = ga::BestSoFar{std::vector<double>(x.begin(), x.end()), r, generation};
    has_best = true;
  }
}

pagmo::vector_double TuningBfe::operator()(const pagmo::problem& p,
                                           const pagmo::vector_double& dvs) const {
  const TuningUdp* udp = p.extract<TuningUdp>();
  if (udp == nullptr) throw std::logic_error("TuningBfe: not a vssga tuning problem");
  Context& c = *udp->context;
  const std::size_t dim = c.problem->dimension();
  const std::size_t n = dvs.size() / dim;
  c.reserve(n);
  const std::span<const double> all(dvs);
  for (std::size_t i = 0; i < n; ++i) c.hash_point(all.subspan(i * dim, dim));
  if (c.replaying) {
    const std::span<const double> saved = c.replay(n);
    return pagmo::vector_double(saved.begin(), saved.end());
  }
  c.results.resize(n);
  c.evaluator->evaluate(dvs, c.results);
  pagmo::vector_double f(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.record(all.subspan(i * dim, dim), c.results[i]);
    f[i] = c.results[i].cost;
  }
  return f;
}

std::shared_ptr<Context> make_context(const core::EvaluationProblem& problem,
                                      core::BatchEvaluator& evaluator,
                                      std::span<const double> lower,
                                      std::span<const double> upper) {
  auto c = std::make_shared<Context>();
  c->problem = &problem;
  c->evaluator = &evaluator;
  c->workspace = problem.make_workspace();
  c->lower.assign(lower.begin(), lower.end());
  c->upper.assign(upper.begin(), upper.end());
  return c;
}

}  // namespace vssga::app::pagmo_adapter
