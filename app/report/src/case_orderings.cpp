#include "vssga/app/report/case_orderings.hpp"

namespace vssga::app {

std::vector<CaseOrdering> publication_orderings(const std::map<int, double>& median_by_case) {
  std::vector<CaseOrdering> out;
  for (const auto& pair : kPublicationOrderings) {
    const auto lower = median_by_case.find(pair[0]), higher = median_by_case.find(pair[1]);
    if (lower == median_by_case.end() || higher == median_by_case.end()) continue;
    out.push_back(CaseOrdering{pair[0], pair[1], lower->second, higher->second,
                               lower->second < higher->second});
  }
  return out;
}

}  // namespace vssga::app
