// The sweep file that the sweep tests of several suites run: small enough for a test, large
// enough to have every kind of axis (case, seed, VSS on/off).
#pragma once

#include <fmt/format.h>

#include <string>

namespace vssga::test {

/// TOML of a sweep of 4 tune runs (cases 1 and 2 x seed 1 x VSS on/off), population 8, a 0.5 s
/// motion, `generations` generations per run (a kill campaign wants runs long enough to be
/// killed in the middle; a resume test wants them short).
inline std::string tiny_sweep_toml(int generations) {
  return fmt::format(R"([sweep]
name = "tiny"
[base.ga]
population = 8
generations = {}
elites = 2
[base.trajectory]
total_time_s = 0.5
ramp_time_s = 0.125
[axes]
case = [1, 2]
seed = [1]
vss = [true, false]
)",
                     generations);
}

}  // namespace vssga::test
