#pragma once
/// An independent oracle of the closed loop for the tests: the servo loop of docs/METHOD.md
/// section 4 put together from the public Eigen-based functions (ResolvedAccelerationController,
/// forward_dynamics, forward_kinematics), which the templated kernels must follow operation for
/// operation. Simulator::run (the kernels' double instantiation) is held to it bit for bit, so
/// the kernels are checked against code written apart from them. For the ideal plant only:
/// what it does not model is tested on hand-computed sequences instead.

#include "vssga/sim/robot_model.hpp"
#include "vssga/sim/simulator.hpp"

namespace vssga::test {

/// The outcome (and, into `trace` when given, the samples) Simulator::run must give for
/// `gains`; `controller_model` is the controller's model `simulator` was built with.
[[nodiscard]] sim::SimulationOutcome reference_run(const sim::Simulator& simulator,
                                                   const sim::RobotModel& controller_model,
                                                   const sim::Gains& gains,
                                                   sim::TraceSink* trace = nullptr);

}  // namespace vssga::test
