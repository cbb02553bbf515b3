#include "vssga/app/report/arm_comparisons.hpp"

namespace vssga::app {

ArmComparisons compare_with_reference(const ArmGroup& group) {
  ArmComparisons out;
  out.tests.resize(group.arms.size());
  const Arm& reference = group.arms.front();
  for (std::size_t m = 0; m < kArmMeasures.size(); ++m) {
    const auto field = kArmMeasures[m].field;
    std::vector<double> p;
    std::vector<std::size_t> tested;
    for (std::size_t a = 1; a < group.arms.size(); ++a) {
      if (group.arms[a].runs.empty() || reference.runs.empty()) continue;
      const MannWhitneyResult t =
          mann_whitney_u(values_of(group.arms[a].runs, field), values_of(reference.runs, field));
      out.tests[a][m] = ArmTest{t, 1};
      p.push_back(t.p);
      tested.push_back(a);
    }
    // One family per group and measure: the arms compared with the reference.
    const std::vector<double> holm = holm_adjusted(p);
    for (std::size_t k = 0; k < tested.size(); ++k) out.tests[tested[k]][m]->p_holm = holm[k];
  }
  return out;
}

}  // namespace vssga::app
