// std::experimental::simd of 4 doubles (GCC 12's Parallelism TS 2) as a lane type of
// sim/src/kernels.hxx, for bench_simd_layer.cpp. Included by kernels.hxx inside the kernel
// namespace (VSSGA_KERNEL_LANE_ADAPTER). No header guard: one inclusion per namespace.
// deduce_t picks the ABI of one AVX register for 4 doubles (what native_simd is with -mavx2,
// and still 4 wide where -march=native enables AVX-512); the fixed_size ABI was 5.5 times
// slower (bench/README.md).

using StdxLane = std::experimental::simd<double, std::experimental::simd_abi::deduce_t<double, 4>>;
using StdxMask = StdxLane::mask_type;
static_assert(StdxLane::size() == 4);

inline StdxLane select(const StdxMask& m, const StdxLane& a, const StdxLane& b) {
  StdxLane r = b;
  std::experimental::where(m, r) = a;
  return r;
}
inline bool any_of(const StdxMask& m) { return std::experimental::any_of(m); }
inline bool all_of(const StdxMask& m) { return std::experimental::all_of(m); }
inline StdxLane ksqrt(const StdxLane& x) { return std::experimental::sqrt(x); }
inline StdxLane kabs(const StdxLane& x) { return std::experimental::abs(x); }
inline StdxLane ktrunc(const StdxLane& x) { return std::experimental::trunc(x); }
inline StdxLane kfloor(const StdxLane& x) { return std::experimental::floor(x); }

template <>
struct LaneTraits<StdxLane> {
  static constexpr int kLanes = 4;
  using Mask = StdxMask;
  static double get(const StdxLane& x, int i) { return x[i]; }
  static void set(StdxLane& x, int i, double value) { x[i] = value; }
  static bool get(const Mask& m, int i) { return m[i]; }
  static Mask all_true() { return Mask(true); }
};
