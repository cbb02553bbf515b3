#include "vssga/sim/condition_bound.hpp"

#include <cmath>

namespace vssga::sim {

bool rcond_certainly_at_least(const Eigen::PartialPivLU<Matrix6>& lu, double l1_norm,
                              double min_rcond) {
  const Matrix6& a = lu.matrixLU();  // L below the diagonal (unit diagonal), U on and above
  double y[6];                       // M(U)^T y = e
  double bound_u = 0.0;
  for (int i = 0; i < 6; ++i) {
    double s = 1.0;
    for (int k = 0; k < i; ++k) s = s + std::abs(a(k, i)) * y[k];
    y[i] = s / std::abs(a(i, i));
    bound_u = bound_u + y[i];
  }
  double z[6];  // M(L)^T z = e
  double bound_l = 0.0;
  for (int i = 5; i >= 0; --i) {
    double s = 1.0;
    for (int k = i + 1; k < 6; ++k) s = s + std::abs(a(k, i)) * z[k];
    z[i] = s;
    bound_l = bound_l + z[i];
  }
  const double condition_bound = (bound_u * bound_l) * l1_norm;
  return condition_bound * (min_rcond * (1.0 + 1e-6)) <= 1.0;
}

}  // namespace vssga::sim
