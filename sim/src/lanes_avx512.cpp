// Lanes on AVX-512F (compiled with -mavx512f, contraction off): 8 doubles a register.
#define VSSGA_KERNEL_NS lanes_avx512
#include "lanes_impl.inc"

namespace vssga::sim::detail {
VSSGA_LANE_ENTRY(run_lanes_avx512_8, 8)
}  // namespace vssga::sim::detail
