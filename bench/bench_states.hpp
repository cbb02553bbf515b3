#pragma once
/// A fixed pool of pseudo-random states, cycled through by the benchmarks so that no result can
/// be constant-folded or cached by the branch predictor on one input.

#include <array>
#include <cstdint>

#include "vssga/sim/robot_model.hpp"

namespace vssga::bench {

struct BenchState {
  sim::JointVector q, qd, qdd;
};

inline constexpr std::size_t kStatePoolSize = 64;

inline std::array<BenchState, kStatePoolSize> make_state_pool(const sim::RobotModel& model) {
  std::uint64_t s = 12345;
  const auto next01 = [&s] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  std::array<BenchState, kStatePoolSize> pool;
  for (BenchState& state : pool) {
    for (int j = 0; j < 6; ++j) {
      const auto& link = model.link(static_cast<std::size_t>(j));
      state.q[j] = link.q_min_rad + (link.q_max_rad - link.q_min_rad) * next01();
      state.qd[j] = -2 + 4 * next01();
      state.qdd[j] = -5 + 10 * next01();
    }
  }
  return pool;
}

}  // namespace vssga::bench
