// Lanes on baseline x86-64 (SSE2): 2 doubles a register; width 4 uses two.
#define VSSGA_KERNEL_NS lanes_sse2
#include "lanes_impl.inc"

namespace vssga::sim::detail {
VSSGA_LANE_ENTRY(run_lanes_sse2_2, 2)
VSSGA_LANE_ENTRY(run_lanes_sse2_4, 4)
}  // namespace vssga::sim::detail
