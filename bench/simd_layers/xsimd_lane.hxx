// xsimd::batch<double, xsimd::avx2> (libxsimd-dev 8.1) as a lane type of sim/src/kernels.hxx,
// for bench_simd_layer.cpp. Included by kernels.hxx inside the kernel namespace
// (VSSGA_KERNEL_LANE_ADAPTER). No header guard: one inclusion per namespace.

using XsimdLane = xsimd::batch<double, xsimd::avx2>;
using XsimdMask = xsimd::batch_bool<double, xsimd::avx2>;

inline XsimdLane select(const XsimdMask& m, const XsimdLane& a, const XsimdLane& b) {
  return xsimd::select(m, a, b);
}
inline bool any_of(const XsimdMask& m) { return xsimd::any(m); }
inline bool all_of(const XsimdMask& m) { return xsimd::all(m); }
inline XsimdLane ksqrt(const XsimdLane& x) { return xsimd::sqrt(x); }
inline XsimdLane kabs(const XsimdLane& x) { return xsimd::abs(x); }
inline XsimdLane ktrunc(const XsimdLane& x) { return xsimd::trunc(x); }
inline XsimdLane kfloor(const XsimdLane& x) { return xsimd::floor(x); }

template <>
struct LaneTraits<XsimdLane> {
  static constexpr int kLanes = 4;
  using Mask = XsimdMask;
  static double get(const XsimdLane& x, int i) {
    alignas(32) double v[4];
    x.store_aligned(v);
    return v[i];
  }
  static void set(XsimdLane& x, int i, double value) {
    alignas(32) double v[4];
    x.store_aligned(v);
    v[i] = value;
    x = XsimdLane::load_aligned(v);
  }
  static bool get(const Mask& m, int i) {
    alignas(32) bool v[4];
    m.store_aligned(v);
    return v[i];
  }
  static Mask all_true() { return Mask(true); }
};
