// The dynamics kernels allocate nothing per call.
#include <doctest/doctest.h>

#include <vector>

#include "allocation_counter.hpp"
#include "test_support.hpp"
#include "vssga/sim/dynamics.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/simulator.hpp"

TEST_CASE("no allocation: kinematics and dynamics kernels allocate nothing") {
  using namespace vssga;
  const sim::RobotModel& model = sim::puma560();
  test::TestRng rng(31);
  sim::DynamicsWorkspace ws;
  sim::Matrix6 jacobian;
  const sim::JointVector q = rng.within_limits(model), qd = rng.joint_vector(-2, 2),
                         qdd = rng.joint_vector(-5, 5);
  double sink = 0;
  const std::size_t before = test::allocation_count();
  for (int k = 0; k < 100; ++k) {
    sink += sim::inverse_dynamics(model, q, qd, qdd, sim::DynamicsOptions{}, ws).sum();
    sink += sim::forward_dynamics(model, q, qd, qdd, sim::DynamicsOptions{}, ws).sum();
    sink += sim::mass_matrix(model, q, true, ws).sum();
    sink += sim::bias_torque(model, q, qd, ws).sum();
    sim::compute_joint_trig(model, q, ws.trig);
    sim::forward_kinematics(model, ws.trig, ws.frames);
    sim::geometric_jacobian(ws.frames, jacobian);
    sink += jacobian.sum() + sim::jacobian_dot_times_qd(ws.frames, qd).sum();
  }
  CHECK(test::allocation_count() == before);
  CHECK(std::isfinite(sink));
}

TEST_CASE("no allocation: the counter does see a heap allocation") {
  const std::size_t before = vssga::test::allocation_count();
  auto* p = new int(3);
  CHECK(vssga::test::allocation_count() == before + 1);
  delete p;
}

TEST_CASE("no allocation: a whole batched simulation allocates nothing, for every lane kernel") {
  using namespace vssga;
  const sim::Simulator simulator(sim::puma560(), sim::puma560(), sim::case_trajectory(2), {});
  std::vector<sim::Gains> sets(9);  // not a multiple of any width: a padded last chunk
  for (std::size_t i = 0; i < sets.size(); ++i) sets[i].kp *= 0.5 + 0.125 * static_cast<double>(i);
  std::vector<sim::SimulationOutcome> out(sets.size());
  const std::vector<sim::LaneKernel> kernels = sim::available_lane_kernels();  // allocates
  for (const sim::LaneKernel kernel : kernels) {
    CAPTURE(kernel.width);
    const std::size_t before = test::allocation_count();
    simulator.run_batch(sets, out, kernel);
    CHECK(test::allocation_count() == before);
    CHECK(out.back().steps > 0);
  }
}
