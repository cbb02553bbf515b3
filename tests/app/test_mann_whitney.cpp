// The Mann-Whitney U test and the quantiles of the report, against textbook values.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "vssga/app/report/mann_whitney.hpp"
#include "vssga/app/report/quantiles.hpp"

namespace {

using vssga::app::mann_whitney_u;

/// Exact two-sided p by brute force: every way of choosing which n_x of the pooled values
/// belong to x, with midranks; for cross-checking the knapsack count.
double brute_force_p(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> all(x);
  all.insert(all.end(), y.begin(), y.end());
  const std::size_t n = all.size();
  std::vector<double> rank(n);
  for (std::size_t i = 0; i < n; ++i) {
    double below = 0, equal = 0;
    for (const double v : all) {
      below += v < all[i];
      equal += v == all[i];
    }
    rank[i] = below + (equal + 1) / 2;
  }
  double observed = 0;
  for (std::size_t i = 0; i < x.size(); ++i) observed += rank[i];
  double total = 0, le = 0, ge = 0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    if (static_cast<std::size_t>(__builtin_popcount(mask)) != x.size()) continue;
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (mask & (1u << i)) s += rank[i];
    }
    total += 1;
    le += s <= observed + 1e-9;
    ge += s >= observed - 1e-9;
  }
  return std::min(1.0, 2 * std::min(le, ge) / total);
}

}  // namespace

TEST_CASE(
    "Mann-Whitney: SciPy's documented example (U = 17, exact p = 1/9, asymptotic p = 0.11135)") {
  // scipy.stats.mannwhitneyu documentation: males = [19, 22, 16, 29, 24], females = [20, 11, 17,
  // 12]
  // -> statistic 17.0, pvalue 0.1111111111111111 (exact), 0.11134688653314041 (asymptotic).
  const std::vector<double> x{19, 22, 16, 29, 24}, y{20, 11, 17, 12};
  const auto r = mann_whitney_u(x, y);
  CHECK(r.n_x == 5);
  CHECK(r.n_y == 4);
  CHECK(r.u_x == 17);
  CHECK(r.u_y == 3);
  CHECK(r.u == 3);
  CHECK_FALSE(r.ties);
  REQUIRE(r.p_exact.has_value());
  CHECK(*r.p_exact == doctest::Approx(1.0 / 9.0).epsilon(1e-12));  // 2 * 7 / C(9, 4)
  CHECK(r.p == *r.p_exact);
  CHECK(r.p_normal == doctest::Approx(0.11134688653314041).epsilon(1e-10));
  CHECK(r.z == doctest::Approx(6.5 / std::sqrt(50.0 / 3.0)).epsilon(1e-12));
  CHECK(r.rank_biserial == doctest::Approx(-0.7));
  CHECK(r.prob_x_less == doctest::Approx(0.15));
  // Swapping the samples mirrors every statistic.
  const auto s = mann_whitney_u(y, x);
  CHECK(s.u_x == 3);
  CHECK(s.z == doctest::Approx(-r.z));
  CHECK(*s.p_exact == doctest::Approx(*r.p_exact));
  CHECK(s.rank_biserial == doctest::Approx(0.7));
}

TEST_CASE(
    "Mann-Whitney: the exact table for n1 = n2 = 5 (critical U = 2 at alpha = 0.05, two-sided)") {
  // The null distribution of U for 5 and 5 (252 arrangements) starts 1, 1, 2, 3, 5, ...:
  // P(U <= 2) = 4/252, P(U <= 3) = 7/252, P(U <= 4) = 12/252.
  const std::vector<double> y{5, 6, 8, 9, 10};
  CHECK(*mann_whitney_u(std::vector<double>{1, 2, 3, 4, 7}, y).p_exact ==
        doctest::Approx(8.0 / 252));  // U = 2
  CHECK(*mann_whitney_u(std::vector<double>{1, 2, 3, 4, 5.5}, y).p_exact ==
        doctest::Approx(4.0 / 252));  // U = 1
  CHECK(mann_whitney_u(std::vector<double>{1, 2, 3, 4, 7}, y).u == 2);
  CHECK(*mann_whitney_u(std::vector<double>{1, 2, 3, 5.5, 7}, y).p_exact ==
        doctest::Approx(14.0 / 252));  // U = 3
  CHECK(*mann_whitney_u(std::vector<double>{1, 2, 3, 6.5, 7}, y).p_exact ==
        doctest::Approx(24.0 / 252));  // U = 4
  // Complete separation: the smallest possible p, 2 / C(10, 5).
  const auto apart = mann_whitney_u(std::vector<double>{1, 2, 3, 4, 4.5}, y);
  CHECK(apart.u == 0);
  CHECK(*apart.p_exact == doctest::Approx(2.0 / 252));
  CHECK(apart.rank_biserial == 1.0);
  CHECK(apart.prob_x_less == 1.0);
}

TEST_CASE("Mann-Whitney: ties use midranks and the tie-corrected variance") {
  // x = 1 2 2 3, y = 2 3 4 5: midranks 1 | 3 3 3 | 5.5 5.5 | 7 | 8, R_x = 12.5, U_x = 2.5.
  // sigma^2 = 16/12 (9 - (24 + 6) / 56) = 79/7; z = -(5.5 - 0.5) / sqrt(79/7).
  const std::vector<double> x{1, 2, 2, 3}, y{2, 3, 4, 5};
  const auto r = mann_whitney_u(x, y);
  CHECK(r.ties);
  CHECK(r.u_x == 2.5);
  CHECK(r.u_y == 13.5);
  CHECK(r.z == doctest::Approx(-5.0 / std::sqrt(79.0 / 7.0)).epsilon(1e-12));
  CHECK(r.p_normal ==
        doctest::Approx(std::erfc(5.0 / std::sqrt(79.0 / 7.0) / std::sqrt(2.0))).epsilon(1e-12));
  CHECK(r.p_normal == doctest::Approx(0.13666).epsilon(1e-3));
  REQUIRE(r.p_exact.has_value());
  CHECK(*r.p_exact == doctest::Approx(brute_force_p(x, y)).epsilon(1e-12));
  // Every value equal: no evidence either way.
  const auto same = mann_whitney_u(std::vector<double>{3, 3}, std::vector<double>{3, 3, 3});
  CHECK(same.z == 0);
  CHECK(same.p_normal == 1);
  CHECK(*same.p_exact == 1);
}

TEST_CASE(
    "Mann-Whitney: exact p matches brute force, and large samples use the normal approximation") {
  const std::vector<double> x{0.21, 0.19, 0.25, 0.19, 0.30, 0.22},
      y{0.24, 0.26, 0.19, 0.31, 0.28, 0.27, 0.33};
  CHECK(*mann_whitney_u(x, y).p_exact == doctest::Approx(brute_force_p(x, y)).epsilon(1e-12));
  std::vector<double> a, b;
  for (int i = 0; i < 40; ++i) {
    a.push_back(i);
    b.push_back(i + 10.5);
  }
  const auto r = mann_whitney_u(a, b);
  CHECK_FALSE(r.p_exact.has_value());  // 80 > kExactLimit
  CHECK(r.p == r.p_normal);
  // U_x = sum over a of #b below = 0 + ... : b_j = j + 10.5 < a_i = i iff j <= i - 11.
  double u = 0;
  for (int i = 0; i < 40; ++i) u += std::max(0, i - 10);
  CHECK(r.u_x == u);
  CHECK(r.z == doctest::Approx((u - 800 + 0.5) / std::sqrt(1600.0 * 81 / 12)).epsilon(1e-12));
  CHECK_THROWS_AS((void)mann_whitney_u(std::vector<double>{}, b), std::invalid_argument);
  CHECK_THROWS_AS((void)mann_whitney_u(std::vector<double>{NAN}, b), std::invalid_argument);
}

TEST_CASE("quantile: type 7 (R and NumPy default)") {
  using vssga::app::quantile;
  const std::vector<double> v{7, 1, 3, 5};  // sorted 1 3 5 7
  CHECK(quantile(v, 0) == 1);
  CHECK(quantile(v, 1) == 7);
  CHECK(quantile(v, 0.5) == 4);
  CHECK(quantile(v, 0.25) == 2.5);  // h = 0.75: 1 + 0.75 * 2
  CHECK(quantile(v, 0.75) == 5.5);
  CHECK(quantile(std::vector<double>{2}, 0.3) == 2);
  CHECK_THROWS_AS((void)quantile(std::vector<double>{}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS((void)quantile(v, 1.5), std::invalid_argument);
}

TEST_CASE("Holm: step-down adjusted p-values in input order (R's p.adjust(method = \"holm\"))") {
  // p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") = 0.03 0.06 0.06 0.02
  const std::vector<double> p{0.01, 0.04, 0.03, 0.005};
  const std::vector<double> adjusted = vssga::app::holm_adjusted(p);
  REQUIRE(adjusted.size() == 4);
  CHECK(adjusted[0] == doctest::Approx(0.03).epsilon(1e-12));
  CHECK(adjusted[1] == doctest::Approx(0.06).epsilon(1e-12));
  CHECK(adjusted[2] == doctest::Approx(0.06).epsilon(1e-12));
  CHECK(adjusted[3] == doctest::Approx(0.02).epsilon(1e-12));
  // Capped at 1, monotone; one p is unchanged; none is empty.
  CHECK(vssga::app::holm_adjusted(std::vector<double>{0.6, 0.5}) == std::vector<double>{1.0, 1.0});
  CHECK(vssga::app::holm_adjusted(std::vector<double>{0.2}) == std::vector<double>{0.2});
  CHECK(vssga::app::holm_adjusted(std::vector<double>{}).empty());
  CHECK_THROWS_AS((void)vssga::app::holm_adjusted(std::vector<double>{1.5}), std::invalid_argument);
}
