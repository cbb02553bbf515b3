#pragma once
/// The orderings of the cases that the publication's Table 2 shows, checked on a sweep's
/// medians. Pure functions.

#include <map>
#include <vector>

namespace vssga::app {

/// One ordering "case lower < case higher" of the median final best Ev.
struct CaseOrdering {
  int lower_case = 0, higher_case = 0;
  double lower_median = 0, higher_median = 0;
  /// lower_median < higher_median (strictly).
  bool holds = false;
};

/// The orderings of the publication's Table 2 as {lower, higher} cases, in the order the report
/// prints them: case 1 < case 2, case 3 < case 4, case 1 < case 3, case 2 < case 4.
inline constexpr int kPublicationOrderings[4][2] = {{1, 2}, {3, 4}, {1, 3}, {2, 4}};

/// Each of kPublicationOrderings whose two cases have a median in `median_by_case` (case ->
/// median final best Ev), in that order, with whether it holds.
[[nodiscard]] std::vector<CaseOrdering> publication_orderings(
    const std::map<int, double>& median_by_case);

}  // namespace vssga::app
