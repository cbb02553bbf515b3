#include "vssga/app/report/sweep_report.hpp"

#include <fmt/format.h>

#include <new>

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
fs::path report_entry(const fs::path& dir, const ReportArms* arms,
                      const PlotOptions& plot_options) {
  try {
    const SweepResults sweep = read_sweep_results(dir);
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

fs::path write_sweep_report(const fs::path& dir, const PlotOptions& plot_options) {
  return report_entry(dir, nullptr, plot_options);
}

fs::path write_sweep_report(const fs::path& dir, const ReportArms& arms,
                            const PlotOptions& plot_options) {
  return report_entry(dir, &arms, plot_options);
}

}  // namespace vssga::app
