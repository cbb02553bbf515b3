#include "vssga/app/report/sweep_report.hpp"

#include <fmt/format.h>

#include <new>
#include <utility>
#include <vector>

#include "vssga/app/report/arms_report.hpp"
#include "vssga/app/report/report_input.hpp"
#include "vssga/app/report/two_arm_report.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

namespace fs = std::filesystem;
using core::InputError;

/// Reads the sweep and writes the report that `arms` asks for (nullptr: the two-arm one), with
/// the faults of the environment turned into input errors that name what failed.
fs::path report_entry(const fs::path& dir, const ReportArms* arms, const PlotOptions& plot_options,
                      const std::vector<fs::path>& with) {
  try {
    std::vector<SweepResults> parts;
    parts.push_back(read_sweep_results(dir));
    for (const fs::path& other : with) {
      try {
        parts.push_back(read_sweep_results(other));
      } catch (const InputError& e) {
        throw e.with_context(fmt::format("--with {}", other.string()));
      } catch (const fs::filesystem_error& e) {
        throw InputError(fmt::format("--with {}", other.string()),
                         "a sweep directory that can be read",
                         fmt::format("\"{}\" ({})", e.path1().string(), e.code().message()));
      }
    }
    const SweepResults sweep = merge_sweep_results(std::move(parts));
    return arms != nullptr ? write_arms_report(dir, sweep, *arms, plot_options)
                           : write_two_arm_report(dir, sweep, plot_options);
  } catch (const fs::filesystem_error& e) {
    // An environment fault (plots/ a file, a permission): exit 2 naming the path.
    throw InputError("DIR", "paths that can be read and written",
                     fmt::format("\"{}\" ({})", e.path1().string(), e.code().message()));
  } catch (const std::bad_alloc&) {
    throw InputError("memory", "enough memory for vssga report (ulimit -v?)",
                     "out of memory (std::bad_alloc)");
  }
}

}  // namespace

fs::path write_sweep_report(const fs::path& dir, const PlotOptions& plot_options,
                            const std::vector<fs::path>& with) {
  return report_entry(dir, nullptr, plot_options, with);
}

fs::path write_sweep_report(const fs::path& dir, const ReportArms& arms,
                            const PlotOptions& plot_options, const std::vector<fs::path>& with) {
  return report_entry(dir, &arms, plot_options, with);
}

}  // namespace vssga::app
