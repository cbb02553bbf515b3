// Lanes on AVX2 (compiled with -mavx2, without FMA): 4 doubles a register; width 8 uses two.
#define VSSGA_KERNEL_NS lanes_avx2
#include "lanes_impl.inc"

namespace vssga::sim::detail {
VSSGA_LANE_ENTRY(run_lanes_avx2_4, 4)
VSSGA_LANE_ENTRY(run_lanes_avx2_8, 8)
}  // namespace vssga::sim::detail
