#pragma once
/// A cheap certificate for the controller's singularity test: is the 1-norm condition estimate
/// of an LU factorisation (Eigen's PartialPivLU::rcond, Higham's estimate) certain to be at
/// least a bound, without computing it? The estimate costs up to ten triangular solves; the
/// certificate two, and away from singularities it answers yes, so the estimate runs rarely.

#include <Eigen/LU>

#include "vssga/sim/types.hpp"

namespace vssga::sim {

/// True when lu.rcond() >= min_rcond is certain; false when it is not known (the caller then
/// computes lu.rcond()). `l1_norm` is the factorised matrix's 1-norm, as PartialPivLU keeps it
/// (the largest column sum of |A|). With P A = L U, |U^-1| <= M(U)^-1 and |L^-1| <= M(L)^-1
/// elementwise (M: the comparison matrix), which bounds every solution the estimate forms and
/// hence its ||A^-1||_1; the rounding of the solves is covered by a reserve of 1 + 1e-6. NaN,
/// inf and zero pivots give false. The same test runs in the lane kernels
/// (sim/src/kernels.hxx, lu_rcond_at_least), operation for operation.
[[nodiscard]] bool rcond_certainly_at_least(const Eigen::PartialPivLU<Matrix6>& lu, double l1_norm,
                                            double min_rcond);

}  // namespace vssga::sim
