// The same states through Orocos KDL's solvers, built from the same RobotModel, so that the
// ratio to vssga's kernels is measured in one run. Compiled only when KDL is found.
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "bench_states.hpp"
#include "vssga/sim/puma560.hpp"

namespace {

using namespace vssga;

KDL::Chain make_chain(const sim::RobotModel& model) {
  KDL::Chain chain;
  for (const sim::LinkParameters& p : model.links()) {
    const Eigen::Matrix3d& I = p.inertia_kgm2;
    const KDL::RigidBodyInertia inertia(
        p.mass_kg, KDL::Vector(p.com_m.x(), p.com_m.y(), p.com_m.z()),
        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame::DH(p.a_m, p.alpha_rad, p.d_m, p.offset_rad),
                                  inertia));
  }
  return chain;
}

struct KdlFixture {
  KDL::Chain chain = make_chain(sim::puma560());
  std::array<bench::BenchState, bench::kStatePoolSize> states =
      bench::make_state_pool(sim::puma560());
  std::array<KDL::JntArray, bench::kStatePoolSize> q, qd, qdd;
  KdlFixture() {
    for (std::size_t k = 0; k < bench::kStatePoolSize; ++k) {
      q[k] = KDL::JntArray(6);
      qd[k] = KDL::JntArray(6);
      qdd[k] = KDL::JntArray(6);
      q[k].data = states[k].q;
      qd[k].data = states[k].qd;
      qdd[k].data = states[k].qdd;
    }
  }
};

const KdlFixture& fixture() {
  static const KdlFixture f;
  return f;
}

void BM_Kdl_InverseDynamicsRne(benchmark::State& st) {
  const KdlFixture& f = fixture();
  KDL::ChainIdSolver_RNE solver(f.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray tau(6);
  KDL::Wrenches wrenches(6, KDL::Wrench::Zero());
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t k = i++ % bench::kStatePoolSize;
    solver.CartToJnt(f.q[k], f.qd[k], f.qdd[k], wrenches, tau);
    benchmark::DoNotOptimize(tau.data);
  }
}
BENCHMARK(BM_Kdl_InverseDynamicsRne);

void BM_Kdl_MassMatrix(benchmark::State& st) {
  const KdlFixture& f = fixture();
  KDL::ChainDynParam solver(f.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntSpaceInertiaMatrix mass(6);
  std::size_t i = 0;
  for (auto _ : st) {
    solver.JntToMass(f.q[i++ % bench::kStatePoolSize], mass);
    benchmark::DoNotOptimize(mass.data);
  }
}
BENCHMARK(BM_Kdl_MassMatrix);

void BM_Kdl_FkJacobian(benchmark::State& st) {
  const KdlFixture& f = fixture();
  KDL::ChainFkSolverPos_recursive fk(f.chain);
  KDL::ChainJntToJacSolver jac_solver(f.chain);
  KDL::Frame pose;
  KDL::Jacobian jacobian(6);
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t k = i++ % bench::kStatePoolSize;
    fk.JntToCart(f.q[k], pose);
    jac_solver.JntToJac(f.q[k], jacobian);
    benchmark::DoNotOptimize(pose);
    benchmark::DoNotOptimize(jacobian.data);
  }
}
BENCHMARK(BM_Kdl_FkJacobian);

}  // namespace
