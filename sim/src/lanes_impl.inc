// The body of each lanes_<target>.cpp: the templated kernels of kernels.hxx instantiated for
// Lane<width>, in a namespace of the unit's own (VSSGA_KERNEL_NS), behind plain entry points.
// The unit's flags (sim/CMakeLists.txt) choose the instruction set; nothing else differs.
#include "kernel_types.hxx"
#include "kernels.hxx"

#define VSSGA_LANE_ENTRY(name, width)                                                   \
  void name(const RunInputs& in, const double* gains, LaneOutcome* out) {               \
    VSSGA_KERNEL_NS::RunScratch<VSSGA_KERNEL_NS::Lane<width>> scratch;                  \
    VSSGA_KERNEL_NS::run(in, gains, scratch, out);                                      \
  }
