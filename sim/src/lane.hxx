// A lane of L doubles on GCC's vector extensions, for the templated kernels of kernels.hxx.
// Included inside the per-unit namespace (VSSGA_KERNEL_NS), so each instruction-set unit has
// its own type and its own copies of every function (no ODR clash between -mavx2 and
// baseline code). The compiler maps a width wider than the unit's registers onto several
// registers. Every operation is the IEEE operation of each element: +, -, *, /, sqrt are
// correctly rounded in every width, so lane k computes exactly what the double code computes.
// (No header guard: included once per kernel namespace, by kernels.hxx.)

template <int L>
struct LaneVector;  // GCC takes vector_size only from a non-dependent constant
template <>
struct LaneVector<2> {
  typedef double V __attribute__((vector_size(16)));
  typedef long long I __attribute__((vector_size(16)));
};
template <>
struct LaneVector<4> {
  typedef double V __attribute__((vector_size(32)));
  typedef long long I __attribute__((vector_size(32)));
};
template <>
struct LaneVector<8> {
  typedef double V __attribute__((vector_size(64)));
  typedef long long I __attribute__((vector_size(64)));
};

template <int L>
struct LaneMask {
  typedef typename LaneVector<L>::I M;
  M m;
  friend LaneMask operator&(LaneMask a, LaneMask b) { return {a.m & b.m}; }
  friend LaneMask operator|(LaneMask a, LaneMask b) { return {a.m | b.m}; }
  friend LaneMask operator!(LaneMask a) { return {~a.m}; }
  static LaneMask all_true() { LaneMask r; for (int i = 0; i < L; ++i) r.m[i] = -1; return r; }
  [[nodiscard]] bool lane(int i) const { return m[i] != 0; }
  void set_lane(int i, bool value) { m[i] = value ? -1 : 0; }
};

template <int L>
struct Lane {
  typedef typename LaneVector<L>::V V;
  typedef typename LaneVector<L>::I I;
  V v;
  Lane() = default;
  Lane(double x) {  // NOLINT: implicit broadcast of the model's doubles
    for (int i = 0; i < L; ++i) v[i] = x;
  }
  static Lane from(V value) { Lane r; r.v = value; return r; }
  [[nodiscard]] double lane(int i) const { return v[i]; }
  void set_lane(int i, double x) { v[i] = x; }

  friend Lane operator+(Lane a, Lane b) { return from(a.v + b.v); }
  friend Lane operator-(Lane a, Lane b) { return from(a.v - b.v); }
  friend Lane operator*(Lane a, Lane b) { return from(a.v * b.v); }
  friend Lane operator/(Lane a, Lane b) { return from(a.v / b.v); }
  friend Lane operator-(Lane a) { return from(-a.v); }
  friend LaneMask<L> operator<(Lane a, Lane b) { return {(a.v < b.v)}; }
  friend LaneMask<L> operator<=(Lane a, Lane b) { return {(a.v <= b.v)}; }
  friend LaneMask<L> operator>(Lane a, Lane b) { return {(a.v > b.v)}; }
  friend LaneMask<L> operator>=(Lane a, Lane b) { return {(a.v >= b.v)}; }
  friend LaneMask<L> operator==(Lane a, Lane b) { return {(a.v == b.v)}; }
  friend LaneMask<L> operator!=(Lane a, Lane b) { return {(a.v != b.v)}; }
};

template <int L>
inline Lane<L> select(LaneMask<L> m, Lane<L> a, Lane<L> b) {
  return Lane<L>::from(m.m ? a.v : b.v);
}
/// The lanes' truth values as the bits of one integer where the mask fills one register of the
/// unit's instruction set (movmskpd: the sign bits; vptestmq on AVX-512: the non-zero
/// elements), -1 where it does not. Both read the mask right because every element is 0 or -1
/// (comparisons, &, |, ~, all_true and set_lane make nothing else). The AVX-512 form has not
/// run on the project's machine (no AVX-512); test_lanes covers it where it runs. A loop over the
/// elements costs an extract and an or per lane, and the masks are tested after every pivot of
/// the factorisations and every sin_cos (bench/README.md, "The SIMD layer measured").
template <int L>
inline int sign_bits(LaneMask<L> m) {
#if defined(__AVX512F__)
  if constexpr (L == 8) return static_cast<int>(_mm512_test_epi64_mask((__m512i)m.m, (__m512i)m.m));
#endif
#if defined(__AVX__)
  if constexpr (L == 4) return _mm256_movemask_pd((__m256d)m.m);
#endif
#if defined(__SSE2__)
  if constexpr (L == 2) return _mm_movemask_pd((__m128d)m.m);
#endif
  return -1;
}
template <int L>
inline bool any_of(LaneMask<L> m) {
  if (const int bits = sign_bits(m); bits >= 0) return bits != 0;
  long long r = 0;
  for (int i = 0; i < L; ++i) r |= m.m[i];
  return r != 0;
}
template <int L>
inline bool all_of(LaneMask<L> m) {
  if (const int bits = sign_bits(m); bits >= 0) return bits == (1 << L) - 1;
  long long r = -1;
  for (int i = 0; i < L; ++i) r &= m.m[i];
  return r != 0;
}
template <int L>
inline Lane<L> ksqrt(Lane<L> a) {
  Lane<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = __builtin_sqrt(a.v[i]);
  return r;
}
template <int L>
inline Lane<L> kabs(Lane<L> a) {
  typedef typename Lane<L>::I I;
  const I bits = (I)a.v & (I)(~(0x1ull << 63) + I{});
  return Lane<L>::from((typename Lane<L>::V)bits);
}
/// Round toward zero (what a cast to an integer does), exact for |x| < 2^52.
template <int L>
inline Lane<L> ktrunc(Lane<L> a) {
#if defined(__AVX__)
  if constexpr (L == 4) {
    return Lane<L>::from((typename Lane<L>::V)_mm256_round_pd((__m256d)a.v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC));
  }
#endif
  Lane<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = __builtin_trunc(a.v[i]);
  return r;
}
template <int L>
inline Lane<L> kfloor(Lane<L> a) {
#if defined(__AVX__)
  if constexpr (L == 4) {
    return Lane<L>::from((typename Lane<L>::V)_mm256_round_pd((__m256d)a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
  }
#endif
  Lane<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = __builtin_floor(a.v[i]);
  return r;
}

template <int L>
struct LaneTraits<Lane<L>> {
  static constexpr int kLanes = L;
  using Mask = LaneMask<L>;
  static double get(const Lane<L>& x, int i) { return x.lane(i); }
  static void set(Lane<L>& x, int i, double value) { x.set_lane(i, value); }
  static bool get(const Mask& m, int i) { return m.lane(i); }
  static Mask all_true() { return Mask::all_true(); }
};
