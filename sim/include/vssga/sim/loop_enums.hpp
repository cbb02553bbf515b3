#pragma once
/// The enumerations the closed loop branches on, in a header free of Eigen and of any inline
/// function: the templated kernels (sim/src/kernels.hxx), compiled once per instruction set,
/// read them as they are, so no integer code stands between a setting and the loop.

namespace vssga::sim {

/// Which friction terms act at the joints.
enum class FrictionMode {
  Full,     ///< viscous + Coulomb
  Viscous,  ///< Coulomb off
  None,     ///< no friction
};

/// The twist alpha of a link, classified once so the kernels can skip multiplications by the
/// exact 0 and +-1 of the common right-angle twists.
enum class TwistKind { Zero, PlusHalfPi, MinusHalfPi, General };

enum class Integrator { Rk4, SemiImplicitEuler };

/// What e(k) in Ev is: the position error (default) or the 6-vector with orientation.
enum class ErrorMeasure { Position, Pose };

/// What the controller takes as the joint velocity (docs/METHOD.md section 4.1).
enum class VelocityEstimate {
  Exact,       ///< the plant's q' (an ideal tachometer)
  Difference,  ///< (q_m(n) - q_m(n-1)) / T of the measured angles
  Filtered,    ///< a first-order low-pass of the difference
};

/// Why a run stopped early; None for a run that reached its end.
enum class DivergenceReason { None, NonFiniteState, ErrorBound, SingularJacobian, JointLimit };

}  // namespace vssga::sim
