// The controller's singularity certificate (sim::rcond_certainly_at_least): whenever it says
// "certain", Eigen's estimate really is at least the bound (so skipping the estimate never
// changes a decision), and on the robot's Jacobians it does say so, or it would save nothing.
#include <doctest/doctest.h>

#include <Eigen/QR>
#include <cmath>
#include <limits>

#include "test_support.hpp"
#include "vssga/sim/condition_bound.hpp"
#include "vssga/sim/kinematics.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

using namespace vssga;
using sim::Matrix6;

double l1_norm(const Matrix6& a) {
  return a.cwiseAbs().colwise().sum().maxCoeff();
}

/// A random orthogonal matrix (Q of the QR of a random matrix).
Matrix6 random_orthogonal(test::TestRng& rng) {
  Matrix6 m;
  for (int i = 0; i < 36; ++i) m.data()[i] = rng.uniform(-1, 1);
  return Eigen::HouseholderQR<Matrix6>(m).householderQ();
}

/// U diag(s) V^T with singular values from 1 down to 10^-decades, log-spaced with jitter.
Matrix6 with_condition(test::TestRng& rng, double decades) {
  sim::JointVector s;
  for (int i = 0; i < 6; ++i) s[i] = std::pow(10.0, -decades * rng.uniform(0, 1));
  s[0] = 1.0;
  s[5] = std::pow(10.0, -decades);
  return random_orthogonal(rng) * s.asDiagonal() * random_orthogonal(rng).transpose();
}

}  // namespace

TEST_CASE("condition certificate: 'certain' implies rcond() >= the bound, over 12 decades") {
  test::TestRng rng(61216);
  int certain = 0, total = 0;
  for (int k = 0; k < 4000; ++k) {
    const Matrix6 a = with_condition(rng, rng.uniform(0, 12));
    const Eigen::PartialPivLU<Matrix6> lu(a);
    const double rcond = lu.rcond();
    // Bounds around the estimate itself, where a wrong "certain" would show, and far below it.
    for (const double factor : {1.0, 1.0 + 1e-12, 0.5, 0.1, 1e-2, 1e-3, 1e-4, 1e-6}) {
      const double bound = rcond * factor;
      const bool sure = sim::rcond_certainly_at_least(lu, l1_norm(a), bound);
      ++total;
      if (sure) {
        ++certain;
        CHECK(rcond >= bound);
      }
    }
  }
  // Not vacuous: the certificate answers yes for a good part of these (far below the estimate).
  CHECK(certain > total / 4);
}

TEST_CASE("condition certificate: never certain for singular, zero, NaN or inf matrices") {
  Matrix6 zero = Matrix6::Zero();
  CHECK_FALSE(sim::rcond_certainly_at_least(Eigen::PartialPivLU<Matrix6>(zero), 0.0, 1e-300));
  Matrix6 rank5 = Matrix6::Identity();
  rank5(4, 4) = 0.0;
  CHECK_FALSE(sim::rcond_certainly_at_least(Eigen::PartialPivLU<Matrix6>(rank5), 1.0, 1e-300));
  Matrix6 nan = Matrix6::Identity();
  nan(2, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(
      sim::rcond_certainly_at_least(Eigen::PartialPivLU<Matrix6>(nan), l1_norm(nan), 1e-300));
  CHECK_FALSE(sim::rcond_certainly_at_least(Eigen::PartialPivLU<Matrix6>(nan), 1.0, 1e-300));
  Matrix6 inf = Matrix6::Identity();
  inf(1, 1) = std::numeric_limits<double>::infinity();
  CHECK_FALSE(
      sim::rcond_certainly_at_least(Eigen::PartialPivLU<Matrix6>(inf), l1_norm(inf), 1e-300));
  // The identity: rcond 1; the certificate holds up to its own looseness (36 here), not beyond 1.
  const Matrix6 id = Matrix6::Identity();
  CHECK(sim::rcond_certainly_at_least(Eigen::PartialPivLU<Matrix6>(id), 1.0, 1.0 / 40));
  CHECK_FALSE(sim::rcond_certainly_at_least(Eigen::PartialPivLU<Matrix6>(id), 1.0, 1.01));
}

TEST_CASE("condition certificate: certain for the PUMA 560's Jacobians away from singularities") {
  // The default bound: condition number 1e8. Random configurations within the joint limits,
  // skipping those the estimate itself puts near a singularity (condition above 1e6).
  test::TestRng rng(7);
  int tested = 0, certain = 0;
  for (int k = 0; k < 2000; ++k) {
    sim::JointTrig trig;
    sim::KinematicFrames frames;
    sim::compute_joint_trig(sim::puma560(), rng.within_limits(sim::puma560()), trig);
    sim::forward_kinematics(sim::puma560(), trig, frames);
    Matrix6 jacobian;
    sim::geometric_jacobian(frames, jacobian);
    const Eigen::PartialPivLU<Matrix6> lu(jacobian);
    if (!(lu.rcond() >= 1e-6)) continue;
    ++tested;
    if (sim::rcond_certainly_at_least(lu, l1_norm(jacobian), 1e-8)) ++certain;
  }
  REQUIRE(tested > 1500);
  CHECK(certain == tested);
}
