#pragma once
/// The two-sided Mann-Whitney U (Wilcoxon rank-sum) test of two independent samples, with the
/// normal approximation (tie- and continuity-corrected) and, for small samples, the exact
/// permutation distribution of the rank sum (ties kept as midranks). Pure functions.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace vssga::app {

struct MannWhitneyResult {
  std::size_t n_x = 0, n_y = 0;
  /// U of x: the pairs (x_i, y_j) with x_i > y_j plus half the tied pairs, = R_x - n_x(n_x+1)/2
  /// with R_x the (mid)rank sum of x. u_x + u_y = n_x n_y.
  double u_x = 0, u_y = 0;
  /// min(u_x, u_y), the statistic of printed tables.
  double u = 0;
  /// Normal approximation: z = sign(d) max(|d| - 1/2, 0) / sigma with d = u_x - n_x n_y / 2 and
  /// sigma^2 = n_x n_y / 12 ((n + 1) - sum(t^3 - t) / (n (n - 1))) over tie groups of size t.
  /// Positive when x tends to be larger. 0 when every value is tied.
  double z = 0;
  double p_normal = 1;
  /// Exact two-sided p, 2 min(P(R <= R_x), P(R >= R_x)) capped at 1, over all C(n, n_x)
  /// equally likely assignments of the observed (mid)ranks; when n_x + n_y <= kExactLimit.
  std::optional<double> p_exact;
  /// p_exact when computed, else p_normal.
  double p = 1;
  /// P(x < y) + P(x = y) / 2 over all pairs = u_y / (n_x n_y) (common-language effect size).
  double prob_x_less = 0.5;
  /// Rank-biserial correlation (u_y - u_x) / (n_x n_y) = P(x < y) - P(x > y), in [-1, 1]:
  /// +1 when every x is below every y.
  double rank_biserial = 0;
  /// Whether any two of the n_x + n_y values are equal.
  bool ties = false;
};

inline constexpr std::size_t kExactLimit = 60;

/// Throws std::invalid_argument for an empty sample or a non-finite value.
[[nodiscard]] MannWhitneyResult mann_whitney_u(std::span<const double> x,
                                               std::span<const double> y);

/// Holm's step-down adjustment of m p-values for the family-wise error rate: with p sorted
/// ascending, p~_(i) = max over j <= i of min(1, (m - j + 1) p_(j)); returned in the input
/// order. Ties keep their input order. Throws std::invalid_argument for a p outside [0, 1].
[[nodiscard]] std::vector<double> holm_adjusted(std::span<const double> p);

/// Upper tail of the standard normal, 1 - Phi(z), accurate in the tails (erfc).
[[nodiscard]] double normal_upper_tail(double z);

}  // namespace vssga::app
