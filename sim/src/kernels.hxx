// The simulation's hot kernels written once, templated on the scalar T: double (the scalar
// path, simulator.cpp) or Lane<L> of L doubles (lanes_*.cpp). Include with VSSGA_KERNEL_NS
// defined to a namespace name of the including unit (see kernel_types.hxx for why).
//
// Bit-for-bit contract: every kernel performs, for each lane, exactly the IEEE operations of
// the Eigen-based reference functions in kinematics.cpp, dynamics.cpp and controller.cpp, in
// the same order, including the orders Eigen 3.4 chooses in the portable (SSE2) build: 3-term
// dot products and norms (a0 + a1) + a2; 3x3 products row 0 and 1 as (p0 + p1) + p2 and row 2
// as p0 + (p1 + p2); 6x6 times 6-vector sequential; the LLT, PartialPivLU and its rcond
// estimate as in Eigen's LLT.h, PartialPivLU.h and ConditionEstimator.h, with the unrolled
// triangular solves' sums in Eigen's tree orders (tree_sum / packet_sum below). test_sim
// checks each kernel against its reference on random states. Per-lane branches are masked
// selects; the model's branches (twist kinds, diagonal inertias, tool, integrator, friction
// mode) stay branches. Compile with -ffp-contract=off (no FMA).
// (No header guard on purpose: one inclusion per kernel namespace.)

#include <cmath>
#include <cstddef>
#include <type_traits>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>  // the mask tests of lane.hxx
#endif

#include "kernel_types.hxx"

namespace vssga::sim::detail::VSSGA_KERNEL_NS {

template <class T>
struct LaneTraits;

template <>
struct LaneTraits<double> {
  static constexpr int kLanes = 1;
  using Mask = bool;
  static double get(double x, int) { return x; }
  static void set(double& x, int, double value) { x = value; }
  static bool get(bool m, int) { return m; }
  static bool all_true() { return true; }
};

inline double select(bool m, double a, double b) { return m ? a : b; }
inline bool any_of(bool m) { return m; }
inline bool all_of(bool m) { return m; }
inline double ksqrt(double x) { return std::sqrt(x); }
inline double kabs(double x) { return std::abs(x); }
inline double ktrunc(double x) { return std::trunc(x); }
inline double kfloor(double x) { return std::floor(x); }

#include "lane.hxx"
// Another lane type for the same kernels (bench/bench_simd_layer.cpp instantiates them on
// std::experimental::simd and xsimd to measure the choice of SIMD layer): a file that defines,
// inside this namespace, the type's LaneTraits, select, any_of, all_of, ksqrt, kabs, ktrunc and
// kfloor. The simulator itself never defines it.
#ifdef VSSGA_KERNEL_LANE_ADAPTER
#include VSSGA_KERNEL_LANE_ADAPTER
#endif

template <class T>
using MaskOf = typename LaneTraits<T>::Mask;

// ---------------------------------------------------------------- small fixed-size algebra

template <class T>
struct V3 {
  T x, y, z;
};
template <class T>
inline V3<T> operator+(const V3<T>& a, const V3<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T>
inline V3<T> operator-(const V3<T>& a, const V3<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T>
inline V3<T> operator-(const V3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T>
inline V3<T> scale(const T& s, const V3<T>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T>
inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
inline T dot(const V3<T>& a, const V3<T>& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
template <class T>
inline V3<T> broadcast(const double (&v)[3]) { return {T(v[0]), T(v[1]), T(v[2])}; }

/// A 3x3 matrix, m[row][col].
template <class T>
struct M3 {
  T m[3][3];
};
template <class T>
inline V3<T> col(const M3<T>& a, int c) { return {a.m[0][c], a.m[1][c], a.m[2][c]}; }
template <class T>
inline void set_col(M3<T>& a, int c, const V3<T>& v) {
  a.m[0][c] = v.x;
  a.m[1][c] = v.y;
  a.m[2][c] = v.z;
}
/// Eigen's lazy 3-term product sums: rows 0 and 1 sequential (packet), row 2 as a tree.
template <class T>
inline T row_sum(int row, const T& p0, const T& p1, const T& p2) {
  return row == 2 ? p0 + (p1 + p2) : (p0 + p1) + p2;
}
/// A v for a matrix of T or of the model's doubles.
template <class T, class A>
inline V3<T> matvec(const A& a, const V3<T>& v) {
  V3<T> r;
  r.x = row_sum<T>(0, a[0][0] * v.x, a[0][1] * v.y, a[0][2] * v.z);
  r.y = row_sum<T>(1, a[1][0] * v.x, a[1][1] * v.y, a[1][2] * v.z);
  r.z = row_sum<T>(2, a[2][0] * v.x, a[2][1] * v.y, a[2][2] * v.z);
  return r;
}
/// A B (B of T or of doubles).
template <class T, class B>
inline M3<T> matmul(const M3<T>& a, const B& b) {
  M3<T> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[i][j] = row_sum<T>(i, a.m[i][0] * b[0][j], a.m[i][1] * b[1][j], a.m[i][2] * b[2][j]);
  return r;
}
/// A B^T.
template <class T>
inline M3<T> matmul_transposed(const M3<T>& a, const M3<T>& b) {
  M3<T> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[i][j] = row_sum<T>(i, a.m[i][0] * b.m[j][0], a.m[i][1] * b.m[j][1],
                             a.m[i][2] * b.m[j][2]);
  return r;
}

/// Eigen's non-vectorised unrolled sum of p[0..n): halves, recursively.
template <class T>
inline T tree_sum(const T* p, int n) {
  if (n == 1) return p[0];
  const int h = n / 2;
  return tree_sum(p, h) + tree_sum(p + h, n - h);
}
/// Eigen's SSE2-vectorised sum of p[0..n) (n <= 6): packets of two summed as a tree, the two
/// halves of the packet added, then the odd element.
template <class T>
inline T packet_sum(const T* p, int n) {
  const int packets = n / 2;
  if (packets == 0) return p[0];
  T a, b;
  if (packets == 1) {
    a = p[0];
    b = p[1];
  } else if (packets == 2) {
    a = p[0] + p[2];
    b = p[1] + p[3];
  } else {
    a = p[0] + (p[2] + p[4]);
    b = p[1] + (p[3] + p[5]);
  }
  T r = a + b;
  if (n % 2 != 0) r = r + p[n - 1];
  return r;
}

// ---------------------------------------------------------------- sin/cos (sin_cos.hpp)

/// sin_cos.hpp's sin_cos for each lane, bit for bit: the same reduction and polynomials; the
/// quadrant switch becomes selects; lanes outside |x| < 1e5 take std::sin/std::cos.
/// Always inlined: GCC leaves it a call for the Lane types (not for xsimd's batches, whose
/// operations are marked always_inline), and the call passes its values through memory; with
/// the mask tests and rounding of lane.hxx it closed the gap to xsimd (bench_simd_layer,
/// bench/README.md). Inlining changes no operation.
template <class T>
[[gnu::always_inline]] inline void sin_cos(const T& x, T& sin_out, T& cos_out) {
  using Tr = LaneTraits<T>;
  constexpr double kTwoOverPi = 0.6366197723675814;
  constexpr double kHalfPiHi = 1.5707963267341256;
  constexpr double kHalfPiMid = 6.077100506303966e-11;
  constexpr double kHalfPiLo = 2.0222662487959506e-21;
  const MaskOf<T> in_range = kabs(x) < T(1e5);
  const T xr = select(in_range, x, T(0.0));
  const T scaled = xr * T(kTwoOverPi);
  // static_cast<long long>(scaled +- 0.5) is a round toward zero.
  const T kd = ktrunc(scaled + select(scaled >= T(0.0), T(0.5), T(-0.5)));
  const T r = ((xr - kd * T(kHalfPiHi)) - kd * T(kHalfPiMid)) - kd * T(kHalfPiLo);
  const T r2 = r * r;
  const T s =
      r + r * r2 *
              (T(-0.16666666666666666) +
               r2 * (T(0.008333333333333333) +
                     r2 * (T(-0.0001984126984126984) +
                           r2 * (T(2.7557319223985893e-06) +
                                 r2 * (T(-2.505210838544172e-08) +
                                       r2 * (T(1.6059043836821613e-10) +
                                             r2 * (T(-7.647163731819816e-13) +
                                                   r2 * T(2.8114572543455206e-15))))))));
  const T c =
      T(1.0) + r2 * (T(-0.5) +
                     r2 * (T(0.041666666666666664) +
                           r2 * (T(-0.001388888888888889) +
                                 r2 * (T(2.48015873015873e-05) +
                                       r2 * (T(-2.755731922398589e-07) +
                                             r2 * (T(2.08767569878681e-09) +
                                                   r2 * (T(-1.1470745597729725e-11) +
                                                         r2 * (T(4.779477332387385e-14) +
                                                               r2 * T(-1.5619206968586225e-16)))))))));
  // k & 3 of a two's complement k: k - 4 floor(k / 4), exact in doubles.
  const T quadrant = kd - T(4.0) * kfloor(kd * T(0.25));
  const MaskOf<T> q1 = quadrant == T(1.0), q2 = quadrant == T(2.0), q3 = quadrant == T(3.0);
  T sn = select(q1, c, select(q2, -s, select(q3, -c, s)));
  T cs = select(q1, -s, select(q2, -c, select(q3, s, c)));
  if (!all_of(in_range)) {
    for (int i = 0; i < Tr::kLanes; ++i) {
      if (!Tr::get(in_range, i)) {
        Tr::set(sn, i, std::sin(Tr::get(x, i)));
        Tr::set(cs, i, std::cos(Tr::get(x, i)));
      }
    }
  }
  sin_out = sn;
  cos_out = cs;
}

// ---------------------------------------------------------------- kinematics

template <class T>
struct Trig {
  T c[6], s[6];
};

template <class T>
struct Frames {
  M3<T> rotation[7];
  V3<T> origin[7];
  M3<T> ee_rotation;
  V3<T> ee_position;
};

template <class T>
inline void joint_trig(const KernelModel& model, const T* q, Trig<T>& trig) {
  for (int j = 0; j < 6; ++j) sin_cos(q[j] + T(model.offset[j]), trig.s[j], trig.c[j]);
}

template <class T>
inline void forward_kinematics(const KernelModel& model, const Trig<T>& trig, Frames<T>& f) {
  const T one(1.0), zero(0.0);
  f.rotation[0] = M3<T>{{{one, zero, zero}, {zero, one, zero}, {zero, zero, one}}};
  f.origin[0] = V3<T>{zero, zero, zero};
  for (int j = 0; j < 6; ++j) {
    const M3<T>& parent = f.rotation[j];
    const T c = trig.c[j];
    const T s = trig.s[j];
    const V3<T> p0 = col(parent, 0), p1 = col(parent, 1), p2 = col(parent, 2);
    const V3<T> x = scale(c, p0) + scale(s, p1);
    const V3<T> y_rotated = scale(c, p1) - scale(s, p0);
    M3<T>& child = f.rotation[j + 1];
    set_col(child, 0, x);
    switch (model.twist[j]) {
      case TwistKind::Zero:
        set_col(child, 1, y_rotated);
        set_col(child, 2, p2);
        break;
      case TwistKind::PlusHalfPi:
        set_col(child, 1, p2);
        set_col(child, 2, -y_rotated);
        break;
      case TwistKind::MinusHalfPi:
        set_col(child, 1, -p2);
        set_col(child, 2, y_rotated);
        break;
      case TwistKind::General: {
        const T ca(model.cos_alpha[j]), sa(model.sin_alpha[j]);
        set_col(child, 1, scale(ca, y_rotated) + scale(sa, p2));
        set_col(child, 2, scale(ca, p2) - scale(sa, y_rotated));
      }
    }
    f.origin[j + 1] = (f.origin[j] + scale(T(model.a[j]), x)) + scale(T(model.d[j]), p2);
  }
  if (model.has_tool) {
    f.ee_rotation = matmul(f.rotation[6], model.tool_rotation);
    f.ee_position = f.origin[6] + matvec(f.rotation[6].m, broadcast<T>(model.tool_position));
  } else {
    f.ee_rotation = f.rotation[6];
    f.ee_position = f.origin[6];
  }
}

/// J, [row][col]: rows 0-2 linear, 3-5 angular.
template <class T>
inline void geometric_jacobian(const Frames<T>& f, T (&jac)[6][6]) {
  for (int j = 0; j < 6; ++j) {
    const V3<T> axis = col(f.rotation[j], 2);
    const V3<T> lin = cross(axis, f.ee_position - f.origin[j]);
    jac[0][j] = lin.x;
    jac[1][j] = lin.y;
    jac[2][j] = lin.z;
    jac[3][j] = axis.x;
    jac[4][j] = axis.y;
    jac[5][j] = axis.z;
  }
}

template <class T>
inline void jacobian_dot_times_qd(const Frames<T>& f, const T* qd, T* out) {
  const T zero(0.0);
  V3<T> omega{zero, zero, zero}, omega_dot{zero, zero, zero}, accel{zero, zero, zero};
  for (int j = 0; j < 6; ++j) {
    const V3<T> axis_rate = scale(qd[j], col(f.rotation[j], 2));
    omega_dot = omega_dot + cross(omega, axis_rate);
    omega = omega + axis_rate;
    const V3<T> lever = f.origin[j + 1] - f.origin[j];
    accel = accel + (cross(omega_dot, lever) + cross(omega, cross(omega, lever)));
  }
  const V3<T> tool_lever = f.ee_position - f.origin[6];
  accel = accel + (cross(omega_dot, tool_lever) + cross(omega, cross(omega, tool_lever)));
  out[0] = accel.x;
  out[1] = accel.y;
  out[2] = accel.z;
  out[3] = omega_dot.x;
  out[4] = omega_dot.y;
  out[5] = omega_dot.z;
}

// ---------------------------------------------------------------- dynamics

template <class T>
inline V3<T> to_child(const KernelModel& model, const Trig<T>& trig, int j, const V3<T>& v) {
  const T c = trig.c[j], s = trig.s[j];
  const T x = c * v.x + s * v.y;
  const T y = c * v.y - s * v.x;
  switch (model.twist[j]) {
    case TwistKind::Zero: return {x, y, v.z};
    case TwistKind::PlusHalfPi: return {x, v.z, -y};
    case TwistKind::MinusHalfPi: return {x, -v.z, y};
    case TwistKind::General: break;
  }
  const T ca(model.cos_alpha[j]), sa(model.sin_alpha[j]);
  return {x, ca * y + sa * v.z, ca * v.z - sa * y};
}

template <class T>
inline V3<T> to_parent(const KernelModel& model, const Trig<T>& trig, int j, const V3<T>& v) {
  T y = v.y, z = v.z;
  switch (model.twist[j]) {
    case TwistKind::Zero: break;
    case TwistKind::PlusHalfPi: y = -v.z; z = v.y; break;
    case TwistKind::MinusHalfPi: y = v.z; z = -v.y; break;
    case TwistKind::General: {
      const T ca(model.cos_alpha[j]), sa(model.sin_alpha[j]);
      y = ca * v.y - sa * v.z;
      z = sa * v.y + ca * v.z;
    }
  }
  const T c = trig.c[j], s = trig.s[j];
  return {c * v.x - s * y, s * v.x + c * y, z};
}

template <class T>
inline V3<T> link_inertia_times(const KernelModel& model, int j, const V3<T>& v) {
  if (model.inertia_is_diagonal[j]) {
    const double* d = model.inertia_diagonal[j];
    return {T(d[0]) * v.x, T(d[1]) * v.y, T(d[2]) * v.z};
  }
  return matvec(model.inertia[j], v);
}

/// rigid_body_torque: link-frame recursive Newton-Euler.
template <class T>
inline void rigid_body_torque(const KernelModel& model, const Trig<T>& trig, const T* qd,
                              const T* qdd, bool with_gravity, T* tau) {
  const T zero(0.0);
  V3<T> force[6], moment[6];
  V3<T> omega{zero, zero, zero}, omega_dot{zero, zero, zero};
  V3<T> accel = with_gravity ? -broadcast<T>(model.gravity) : V3<T>{zero, zero, zero};
  for (int j = 0; j < 6; ++j) {
    V3<T> omega_parent = omega;
    omega_parent.z = omega_parent.z + qd[j];
    const V3<T> omega_dot_parent = omega_dot + V3<T>{qd[j] * omega.y, -qd[j] * omega.x, qdd[j]};
    omega = to_child(model, trig, j, omega_parent);
    omega_dot = to_child(model, trig, j, omega_dot_parent);
    const V3<T> p_star = broadcast<T>(model.p_star[j]);
    accel = (cross(omega_dot, p_star) + cross(omega, cross(omega, p_star))) +
            to_child(model, trig, j, accel);
    const V3<T> com = broadcast<T>(model.com[j]);
    const V3<T> com_accel = (cross(omega_dot, com) + cross(omega, cross(omega, com))) + accel;
    force[j] = scale(T(model.mass[j]), com_accel);
    moment[j] = link_inertia_times(model, j, omega_dot) +
                cross(omega, link_inertia_times(model, j, omega));
  }
  V3<T> f{zero, zero, zero}, n{zero, zero, zero};
  for (int jj = 5; jj >= 0; --jj) {
    V3<T> f_child{zero, zero, zero}, n_child{zero, zero, zero};
    if (jj + 1 < 6) {
      f_child = to_parent(model, trig, jj + 1, f);
      n_child = to_parent(model, trig, jj + 1, n);
    }
    const V3<T> p_star = broadcast<T>(model.p_star[jj]);
    const V3<T> lever_com = p_star + broadcast<T>(model.com[jj]);
    f = f_child + force[jj];
    n = ((n_child + cross(p_star, f_child)) + cross(lever_com, force[jj])) + moment[jj];
    tau[jj] = T(model.sin_alpha[jj]) * n.y + T(model.cos_alpha[jj]) * n.z;
  }
}

/// friction_torque for FrictionMode::Full or Viscous; None is never asked for.
template <class T>
inline void friction_torque(const KernelModel& model, const T* qd, FrictionMode mode, T* tau) {
  for (int j = 0; j < 6; ++j) {
    const T value = T(model.viscous[j]) * qd[j];
    if (mode == FrictionMode::Full) {
      const MaskOf<T> positive = qd[j] > T(0.0), negative = qd[j] < T(0.0);
      tau[j] = select(positive, value + T(model.coulomb_positive[j]),
                      select(negative, value + T(model.coulomb_negative[j]), value));
    } else {
      tau[j] = value;
    }
  }
}

template <class T>
struct LinksInBase {
  V3<T> com[6];
  M3<T> inertia[6];
};

template <class T>
inline void links_in_base(const KernelModel& model, const Frames<T>& f, LinksInBase<T>& links) {
  for (int j = 0; j < 6; ++j) {
    const M3<T>& rotation = f.rotation[j + 1];
    links.com[j] = f.origin[j + 1] + matvec(rotation.m, broadcast<T>(model.com[j]));
    // As links_in_base in dynamics.cpp: a diagonal inertia scales R's columns.
    M3<T> rotated;
    if (model.inertia_is_diagonal[j]) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          rotated.m[r][c] = rotation.m[r][c] * T(model.inertia_diagonal[j][c]);
    } else {
      rotated = matmul(rotation, model.inertia[j]);
    }
    links.inertia[j] = matmul_transposed(rotated, rotation);
  }
}

/// mass_matrix_from_links; mass[row][col].
template <class T>
inline void mass_matrix_from_links(const KernelModel& model, const Frames<T>& f,
                                   const LinksInBase<T>& links, bool with_armature,
                                   T (&mass)[6][6]) {
  const T zero(0.0);
  V3<T> axis_moment[6];
  for (int i = 0; i < 6; ++i) axis_moment[i] = cross(col(f.rotation[i], 2), f.origin[i]);
  T composite_mass(0.0);
  V3<T> first_moment{zero, zero, zero};
  M3<T> inertia_at_origin{{{zero, zero, zero}, {zero, zero, zero}, {zero, zero, zero}}};
  for (int jj = 5; jj >= 0; --jj) {
    const T m(model.mass[jj]);
    const V3<T>& com = links.com[jj];
    composite_mass = composite_mass + m;
    first_moment = first_moment + scale(m, com);
    const T squared = dot(com, com);
    const T c[3] = {com.x, com.y, com.z};
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) {
        inertia_at_origin.m[r][k] = inertia_at_origin.m[r][k] + links.inertia[jj].m[r][k];
      }
    }
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) {
        const T identity_part = squared * T(r == k ? 1.0 : 0.0);
        inertia_at_origin.m[r][k] =
            inertia_at_origin.m[r][k] + m * (identity_part - c[r] * c[k]);
      }
    }
    const V3<T> axis = col(f.rotation[jj], 2);
    const V3<T> origin_accel = -axis_moment[jj];
    const V3<T> force = scale(composite_mass, origin_accel) + cross(axis, first_moment);
    const V3<T> n_origin = matvec(inertia_at_origin.m, axis) + cross(first_moment, origin_accel);
    for (int ii = 0; ii <= jj; ++ii) {
      const T value = dot(col(f.rotation[ii], 2), n_origin) - dot(axis_moment[ii], force);
      mass[ii][jj] = value;
      mass[jj][ii] = value;
    }
  }
  if (with_armature) {
    for (int i = 0; i < 6; ++i) mass[i][i] = mass[i][i] + T(model.armature[i]);
  }
}

template <class T>
inline void bias_in_base(const KernelModel& model, const Frames<T>& f, const LinksInBase<T>& links,
                         const T* qd, bool with_gravity, T* tau) {
  const T zero(0.0);
  V3<T> force[6], moment[6];
  V3<T> omega{zero, zero, zero}, omega_dot{zero, zero, zero};
  V3<T> accel = with_gravity ? -broadcast<T>(model.gravity) : V3<T>{zero, zero, zero};
  for (int j = 0; j < 6; ++j) {
    const V3<T> axis_rate = scale(qd[j], col(f.rotation[j], 2));
    omega_dot = omega_dot + cross(omega, axis_rate);
    omega = omega + axis_rate;
    const V3<T> to_com = links.com[j] - f.origin[j];
    const V3<T> com_accel =
        (accel + cross(omega_dot, to_com)) + cross(omega, cross(omega, to_com));
    force[j] = scale(T(model.mass[j]), com_accel);
    moment[j] = matvec(links.inertia[j].m, omega_dot) +
                cross(omega, matvec(links.inertia[j].m, omega));
    const V3<T> lever = f.origin[j + 1] - f.origin[j];
    accel = accel + (cross(omega_dot, lever) + cross(omega, cross(omega, lever)));
  }
  V3<T> fo{zero, zero, zero}, n{zero, zero, zero};
  for (int jj = 5; jj >= 0; --jj) {
    const V3<T>& o = f.origin[jj];
    n = n + ((cross(f.origin[jj + 1] - o, fo) + cross(links.com[jj] - o, force[jj])) +
             moment[jj]);
    fo = fo + force[jj];
    tau[jj] = dot(col(f.rotation[jj], 2), n);
  }
}

/// Eigen's LLT<Matrix6> (unblocked, lower) in place on a[row][col]; a lane whose pivot is not
/// positive stops there, as Eigen's factorisation returns early (its later columns are left).
template <class T>
inline void llt_in_place(T (&a)[6][6]) {
  MaskOf<T> alive = LaneTraits<T>::all_true();
  for (int k = 0; k < 6; ++k) {
    T x = a[k][k];
    if (k > 0) {
      T s = a[k][0] * a[k][0];
      for (int j = 1; j < k; ++j) s = s + a[k][j] * a[k][j];
      x = x - s;
    }
    alive = alive & !(x <= T(0.0));
    if (!any_of(alive)) return;
    x = ksqrt(x);
    a[k][k] = select(alive, x, a[k][k]);
    for (int i = k + 1; i < 6; ++i) {
      T v = a[i][k];
      if (k > 0) {
        T c = T(0.0);
        for (int j = 0; j < k; ++j) c = c + a[i][j] * a[k][j];
        v = v - c;
      }
      a[i][k] = select(alive, v / x, a[i][k]);
    }
  }
}

/// LLT solve L L^T x = b in place (Eigen's unrolled triangular solves).
template <class T>
inline void llt_solve(const T (&l)[6][6], T* b) {
  T p[6];
  for (int i = 0; i < 6; ++i) {
    if (i > 0) {
      for (int k = 0; k < i; ++k) p[k] = l[i][k] * b[k];
      b[i] = b[i] - tree_sum(p, i);
    }
    b[i] = b[i] / l[i][i];
  }
  for (int i = 5; i >= 0; --i) {
    const int n = 5 - i;
    if (n > 0) {
      for (int k = 0; k < n; ++k) p[k] = l[i + 1 + k][i] * b[i + 1 + k];
      b[i] = b[i] - packet_sum(p, n);
    }
    b[i] = b[i] / l[i][i];
  }
}

/// Eigen's PartialPivLU<Matrix6>: LU in place with per-lane row transpositions, and the
/// 1-norm of the matrix for the condition estimate.
template <class T>
struct Lu {
  T a[6][6];
  T transposition[6];  ///< row index swapped with row k at step k (as a double)
  T l1_norm;
};

template <class T>
inline void swap_where(const MaskOf<T>& m, T& x, T& y) {
  const T old_x = x;
  x = select(m, y, x);
  y = select(m, old_x, y);
}

template <class T>
inline void lu_compute(const T (&matrix)[6][6], Lu<T>& lu) {
  for (int j = 0; j < 6; ++j) {
    T p[6];
    for (int i = 0; i < 6; ++i) p[i] = kabs(matrix[i][j]);
    const T column_sum = packet_sum(p, 6);
    lu.l1_norm = j == 0 ? column_sum : select(column_sum > lu.l1_norm, column_sum, lu.l1_norm);
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) lu.a[i][j] = matrix[i][j];
  T (&a)[6][6] = lu.a;
  for (int k = 0; k < 5; ++k) {
    T best = T(static_cast<double>(k));
    T biggest = kabs(a[k][k]);
    for (int i = k + 1; i < 6; ++i) {
      const T v = kabs(a[i][k]);
      const MaskOf<T> bigger = v > biggest;
      biggest = select(bigger, v, biggest);
      best = select(bigger, T(static_cast<double>(i)), best);
    }
    lu.transposition[k] = best;
    const MaskOf<T> nonzero = biggest != T(0.0);
    if constexpr (LaneTraits<T>::kLanes == 1) {
      if (nonzero) {
        const int r = static_cast<int>(best);
        if (r != k)
          for (int j = 0; j < 6; ++j) {
            const T t = a[k][j];
            a[k][j] = a[r][j];
            a[r][j] = t;
          }
        for (int i = k + 1; i < 6; ++i) a[i][k] = a[i][k] / a[k][k];
      }
    } else {
      for (int r = k + 1; r < 6; ++r) {
        const MaskOf<T> swap = nonzero & (best == T(static_cast<double>(r)));
        if (!any_of(swap)) continue;
        for (int j = 0; j < 6; ++j) swap_where(swap, a[k][j], a[r][j]);
      }
      for (int i = k + 1; i < 6; ++i) a[i][k] = select(nonzero, a[i][k] / a[k][k], a[i][k]);
    }
    for (int j = k + 1; j < 6; ++j)
      for (int i = k + 1; i < 6; ++i) a[i][j] = a[i][j] - a[i][k] * a[k][j];
  }
  lu.transposition[5] = T(5.0);
}

template <class T>
inline void apply_transposition(const Lu<T>& lu, int k, T* b) {
  if constexpr (LaneTraits<T>::kLanes == 1) {
    const int r = static_cast<int>(lu.transposition[k]);
    const T t = b[k];
    b[k] = b[r];
    b[r] = t;
  } else {
    for (int r = k + 1; r < 6; ++r) {
      const MaskOf<T> swap = lu.transposition[k] == T(static_cast<double>(r));
      if (any_of(swap)) swap_where(swap, b[k], b[r]);
    }
  }
}

/// x = A^-1 b in place.
template <class T>
inline void lu_solve(const Lu<T>& lu, T* b) {
  for (int k = 0; k < 6; ++k) apply_transposition(lu, k, b);
  const T (&a)[6][6] = lu.a;
  T p[6];
  for (int i = 1; i < 6; ++i) {
    for (int k = 0; k < i; ++k) p[k] = a[i][k] * b[k];
    b[i] = b[i] - tree_sum(p, i);
  }
  for (int i = 5; i >= 0; --i) {
    const int n = 5 - i;
    if (n > 0) {
      for (int k = 0; k < n; ++k) p[k] = a[i][i + 1 + k] * b[i + 1 + k];
      b[i] = b[i] - tree_sum(p, n);
    }
    b[i] = b[i] / a[i][i];
  }
}

/// x = A^-T b in place.
template <class T>
inline void lu_solve_transposed(const Lu<T>& lu, T* b) {
  const T (&a)[6][6] = lu.a;
  T p[6];
  for (int i = 0; i < 6; ++i) {
    if (i > 0) {
      for (int k = 0; k < i; ++k) p[k] = a[k][i] * b[k];
      b[i] = b[i] - packet_sum(p, i);
    }
    b[i] = b[i] / a[i][i];
  }
  for (int i = 4; i >= 0; --i) {
    const int n = 5 - i;
    for (int k = 0; k < n; ++k) p[k] = a[i + 1 + k][i] * b[i + 1 + k];
    b[i] = b[i] - packet_sum(p, n);
  }
  for (int k = 5; k >= 0; --k) apply_transposition(lu, k, b);
}

template <class T>
inline T l1_norm(const T* v) {
  T p[6];
  for (int i = 0; i < 6; ++i) p[i] = kabs(v[i]);
  return packet_sum(p, 6);
}

/// Eigen's rcond_estimate_helper(l1_norm, lu) (Higham's estimate); each lane leaves the
/// iteration where Eigen's loop breaks, by a mask.
template <class T>
inline T lu_rcond(const Lu<T>& lu) {
  using Mask = MaskOf<T>;
  T v[6];
  for (int i = 0; i < 6; ++i) v[i] = T(1.0) / T(6.0);
  lu_solve(lu, v);
  T lower = l1_norm(v);
  T old_lower = lower;
  T sign[6], old_sign[6];
  for (int i = 0; i < 6; ++i) old_sign[i] = T(0.0);
  T old_index(-1.0);
  Mask running = LaneTraits<T>::all_true();
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 6; ++i) sign[i] = select(v[i] < T(0.0), T(-1.0), T(1.0));
    if (k > 0) {
      Mask same = sign[0] == old_sign[0];
      for (int i = 1; i < 6; ++i) same = same & (sign[i] == old_sign[i]);
      running = running & !same;
      if (!any_of(running)) break;
    }
    T w[6];
    for (int i = 0; i < 6; ++i) w[i] = sign[i];
    lu_solve_transposed(lu, w);
    T index(0.0);
    T largest = kabs(w[0]);
    for (int i = 1; i < 6; ++i) {
      const T value = kabs(w[i]);
      const Mask bigger = value > largest;
      largest = select(bigger, value, largest);
      index = select(bigger, T(static_cast<double>(i)), index);
    }
    running = running & !(index == old_index);
    if (!any_of(running)) break;
    for (int i = 0; i < 6; ++i) w[i] = select(index == T(static_cast<double>(i)), T(1.0), T(0.0));
    lu_solve(lu, w);
    const T new_lower = l1_norm(w);
    lower = select(running, new_lower, lower);
    for (int i = 0; i < 6; ++i) v[i] = select(running, w[i], v[i]);
    running = running & !(new_lower <= old_lower);
    if (!any_of(running)) break;
    for (int i = 0; i < 6; ++i) old_sign[i] = select(running, sign[i], old_sign[i]);
    old_index = select(running, index, old_index);
    old_lower = select(running, new_lower, old_lower);
  }
  T alternating[6];
  double alternating_sign = 1.0;
  for (int i = 0; i < 6; ++i) {
    alternating[i] = T(alternating_sign * (1.0 + static_cast<double>(i) / 5.0));
    alternating_sign = -alternating_sign;
  }
  lu_solve(lu, alternating);
  const T alternate_lower = (T(2.0) * l1_norm(alternating)) / T(3.0 * 6.0);
  // numext::maxi(a, b) is (a < b) ? b : a.
  const T inverse_norm = select(lower < alternate_lower, alternate_lower, lower);
  const T rcond = (T(1.0) / inverse_norm) / lu.l1_norm;
  return select(lu.l1_norm == T(0.0), T(0.0), select(inverse_norm == T(0.0), T(0.0), rcond));
}

/// True (per lane) where lu_rcond(lu) is certain to be >= min_rcond, from a bound that costs two
/// positive triangular solves instead of the estimate's up to ten solves; false means "not
/// known", and the caller then computes the estimate. Why it holds: with P A = L U,
/// |U^-1| <= M(U)^-1 and |L^-1| <= M(L)^-1 elementwise (M(.): the comparison matrix, |diagonal|
/// and -|off-diagonal|), so every vector the estimate solves for (a right-hand side of 1-norm
/// 1) has a 1-norm of at most ||M(U)^-1||_1 ||M(L)^-1||_1 <= bound_u bound_l, where bound_u and
/// bound_l sum (rather than take the largest of) the entries of M(U)^-T e and M(L)^-T e, so that
/// a NaN or inf reaches the result. The rounding of the solves and of this product is far
/// below the factor 1 + 1e-6 kept in reserve. A zero pivot or a NaN gives false. The decision
/// "singular" is therefore the same as with the estimate alone, bit for bit.
template <class T>
inline MaskOf<T> lu_rcond_at_least(const Lu<T>& lu, double min_rcond) {
  const T (&a)[6][6] = lu.a;
  T y[6];  // M(U)^T y = e, forward substitution
  T bound_u(0.0);
  for (int i = 0; i < 6; ++i) {
    T s(1.0);
    for (int k = 0; k < i; ++k) s = s + kabs(a[k][i]) * y[k];
    y[i] = s / kabs(a[i][i]);
    bound_u = bound_u + y[i];
  }
  T z[6];  // M(L)^T z = e, back substitution (unit diagonal)
  T bound_l(0.0);
  for (int i = 5; i >= 0; --i) {
    T s(1.0);
    for (int k = i + 1; k < 6; ++k) s = s + kabs(a[k][i]) * z[k];
    z[i] = s;
    bound_l = bound_l + z[i];
  }
  const T condition_bound = (bound_u * bound_l) * lu.l1_norm;
  return condition_bound * T(min_rcond * (1.0 + 1e-6)) <= T(1.0);
}

// ---------------------------------------------------------------- forward dynamics

template <class T>
struct DynamicsScratch {
  Trig<T> trig;
  Frames<T> frames;
  LinksInBase<T> links;
  T mass[6][6];
};

/// forward_dynamics_from_frames with gravity and motor inertia on and the plant's friction mode.
template <class T>
inline void forward_dynamics_from_frames(const KernelModel& model, FrictionMode friction_mode,
                                         const Frames<T>& frames, const T* qd, const T* tau,
                                         DynamicsScratch<T>& ws, T* qdd) {
  links_in_base(model, frames, ws.links);
  mass_matrix_from_links(model, frames, ws.links, true, ws.mass);
  T bias[6];
  bias_in_base(model, frames, ws.links, qd, true, bias);
  for (int i = 0; i < 6; ++i) qdd[i] = tau[i] - bias[i];
  if (friction_mode != FrictionMode::None) {
    T friction[6];
    friction_torque(model, qd, friction_mode, friction);
    for (int i = 0; i < 6; ++i) qdd[i] = qdd[i] - friction[i];
  }
  llt_in_place(ws.mass);
  llt_solve(ws.mass, qdd);
}

/// forward_dynamics with gravity and motor inertia on and the plant's friction mode.
template <class T>
inline void forward_dynamics(const KernelModel& model, FrictionMode friction_mode, const T* q,
                             const T* qd, const T* tau, DynamicsScratch<T>& ws, T* qdd) {
  joint_trig(model, q, ws.trig);
  forward_kinematics(model, ws.trig, ws.frames);
  forward_dynamics_from_frames(model, friction_mode, ws.frames, qd, tau, ws, qdd);
}

// ---------------------------------------------------------------- controller

template <class T>
inline V3<T> orientation_error(const M3<T>& rotation, const double (&ref)[3][3]) {
  V3<T> r_cols[3];
  for (int k = 0; k < 3; ++k) r_cols[k] = {T(ref[0][k]), T(ref[1][k]), T(ref[2][k])};
  const V3<T> sum = (cross(col(rotation, 0), r_cols[0]) + cross(col(rotation, 1), r_cols[1])) +
                    cross(col(rotation, 2), r_cols[2]);
  return scale(T(0.5), sum);
}

template <class T>
struct ControllerScratch {
  DynamicsScratch<T> dynamics;
  T jacobian[6][6];
  Lu<T> lu;
};

/// ResolvedAccelerationController::control. Returns the singular mask; `position_error_norm`
/// is ||e_position||, the divergence test's value.
template <class T>
inline MaskOf<T> control(const RunInputs& in, const T* q, const T* qd, const DesiredPoint& desired,
                         const T* kv, const T* kp, ControllerScratch<T>& ws, T* tau,
                         T& position_error_norm) {
  const KernelModel& model = *in.controller;
  DynamicsScratch<T>& dyn = ws.dynamics;
  joint_trig(model, q, dyn.trig);
  forward_kinematics(model, dyn.trig, dyn.frames);
  geometric_jacobian(dyn.frames, ws.jacobian);
  T error[6];
  const V3<T> position_error = broadcast<T>(desired.position) - dyn.frames.ee_position;
  const V3<T> rotation_error = orientation_error(dyn.frames.ee_rotation, in.orientation);
  error[0] = position_error.x;
  error[1] = position_error.y;
  error[2] = position_error.z;
  error[3] = rotation_error.x;
  error[4] = rotation_error.y;
  error[5] = rotation_error.z;
  position_error_norm = ksqrt(dot(position_error, position_error));
  T velocity[6];
  for (int i = 0; i < 6; ++i) {
    T s = ws.jacobian[i][0] * qd[0];
    for (int k = 1; k < 6; ++k) s = s + ws.jacobian[i][k] * qd[k];
    velocity[i] = s;
  }
  T error_rate[6];
  for (int i = 0; i < 3; ++i) error_rate[i] = T(desired.velocity[i]) - velocity[i];
  for (int i = 3; i < 6; ++i) error_rate[i] = -velocity[i];
  T jdot[6];
  jacobian_dot_times_qd(dyn.frames, qd, jdot);
  T task[6];
  for (int i = 0; i < 6; ++i) {
    const T start = i < 3 ? T(desired.acceleration[i]) : T(0.0);
    task[i] = start + ((kv[i] * error_rate[i] + kp[i] * error[i]) - jdot[i]);
  }
  lu_compute(ws.jacobian, ws.lu);
  // The estimate only where the cheap bound cannot vouch for the condition (rarely).
  const MaskOf<T> certain = lu_rcond_at_least(ws.lu, in.min_reciprocal_condition);
  const MaskOf<T> singular =
      all_of(certain) ? !LaneTraits<T>::all_true()
                      : (!certain) & (!(lu_rcond(ws.lu) >= T(in.min_reciprocal_condition)));
  if constexpr (LaneTraits<T>::kLanes == 1) {
    if (singular) {
      for (int i = 0; i < 6; ++i) tau[i] = 0.0;
      return singular;
    }
  }
  lu_solve(ws.lu, task);  // the joint acceleration
  rigid_body_torque(model, dyn.trig, qd, task, true, tau);
  for (int i = 0; i < 6; ++i) tau[i] = tau[i] + T(model.armature[i]) * task[i];
  return singular;
}

// ---------------------------------------------------------------- servo stages
// What lies between the plant and the controller (docs/METHOD.md section 4.1), one small
// stage each: measurement, velocity estimate, torque clip, delay.

/// The angles the controller sees: q plus the step's noise, then the encoder's count,
/// floor(x c) / c (c = 0: not quantised). `noise`: 6 angles or nullptr.
template <class T>
inline void measure_angles(const ServoInputs& servo, const double* noise, const T* q, T* measured) {
  for (int j = 0; j < 6; ++j) {
    T x = q[j];
    if (noise != nullptr) x = x + T(noise[j]);
    const double c = servo.counts_per_rad[j];
    if (c > 0) x = kfloor(x * T(c)) / T(c);
    measured[j] = x;
  }
}

/// The noise of servo step `step` (nullptr without noise); `buffer` holds it when computed.
inline const double* noise_at_step(const ServoInputs& servo, std::size_t step, double* buffer) {
  if (!servo.has_noise) return nullptr;
  if (servo.noise_rad != nullptr) return servo.noise_rad + 6 * step;
  servo.noise_at(servo.noise_context, step, buffer);
  return buffer;
}

/// The velocity estimator's memory: the previous measured angles and the filter's output.
template <class T>
struct VelocityEstimator {
  T previous[6];
  T filtered[6];

  /// At rest before step 0: q_m(-1) = q_m(0), v_f(-1) = 0.
  void start(const T* measured) {
    for (int j = 0; j < 6; ++j) {
      previous[j] = measured[j];
      filtered[j] = T(0.0);
    }
  }

  /// The estimate of step n from its measured angles (Difference or Filtered).
  void estimate(const ServoInputs& servo, double period_s, const T* measured, T* velocity) {
    for (int j = 0; j < 6; ++j) {
      const T difference = (measured[j] - previous[j]) / T(period_s);
      previous[j] = measured[j];
      if (servo.velocity == VelocityEstimate::Filtered) {
        filtered[j] = filtered[j] + T(servo.filter_gain) * (difference - filtered[j]);
        velocity[j] = filtered[j];
      } else {
        velocity[j] = difference;
      }
    }
  }
};

/// The amplifiers' clip to +-limit; `saturated` counts, per joint, the active lanes' steps in
/// which it acted.
template <class T>
inline void clip_torque(const ServoInputs& servo, const MaskOf<T>& active, T* tau, T* saturated) {
  for (int j = 0; j < 6; ++j) {
    const T limit(servo.torque_limit_nm[j]);
    const MaskOf<T> above = tau[j] > limit, below = tau[j] < -limit;
    tau[j] = select(above, limit, select(below, -limit, tau[j]));
    saturated[j] = select(active & (above | below), saturated[j] + T(1.0), saturated[j]);
  }
}

/// The torques on their way to the motors: what step n commands is applied at step n + d; the
/// first d periods apply none.
template <class T>
struct TorqueDelay {
  T held[kMaxDelayPeriods][6];

  void start() {
    for (auto& slot : held)
      for (T& x : slot) x = T(0.0);
  }

  /// Puts step n's command in and takes out the torque to apply over period n.
  void pass(int delay_periods, std::size_t step, const T* commanded, T* applied) {
    T* slot = held[step % static_cast<std::size_t>(delay_periods)];
    for (int j = 0; j < 6; ++j) {
      applied[j] = slot[j];
      slot[j] = commanded[j];
    }
  }
};

// ---------------------------------------------------------------- the closed loop

/// Simulator::integrate; `frames_at_q` as there (the controller's frames of q, or nullptr).
template <class T>
inline void integrate(const RunInputs& in, T* q, T* qd, const T* tau, const Frames<T>* frames_at_q,
                      DynamicsScratch<T>& ws) {
  const KernelModel& plant = *in.plant;
  const double h = in.servo_period_s / in.substeps;
  const FrictionMode friction = in.plant_friction;
  for (int sub = 0; sub < in.substeps; ++sub) {
    const auto at_start = [&](T* qdd) {
      if (sub == 0 && frames_at_q != nullptr) {
        forward_dynamics_from_frames(plant, friction, *frames_at_q, qd, tau, ws, qdd);
      } else {
        forward_dynamics(plant, friction, q, qd, tau, ws, qdd);
      }
    };
    if (in.integrator == Integrator::SemiImplicitEuler) {
      T qdd[6];
      at_start(qdd);
      for (int i = 0; i < 6; ++i) qd[i] = qd[i] + T(h) * qdd[i];
      for (int i = 0; i < 6; ++i) q[i] = q[i] + T(h) * qd[i];
      continue;
    }
    const T half(h / 2), full(h), sixth(h / 6), two(2.0);
    T a1[6], a2[6], a3[6], a4[6], v2[6], v3[6], v4[6], x[6];
    at_start(a1);
    for (int i = 0; i < 6; ++i) v2[i] = qd[i] + half * a1[i];
    for (int i = 0; i < 6; ++i) x[i] = q[i] + half * qd[i];
    forward_dynamics(plant, friction, x, v2, tau, ws, a2);
    for (int i = 0; i < 6; ++i) v3[i] = qd[i] + half * a2[i];
    for (int i = 0; i < 6; ++i) x[i] = q[i] + half * v2[i];
    forward_dynamics(plant, friction, x, v3, tau, ws, a3);
    for (int i = 0; i < 6; ++i) v4[i] = qd[i] + full * a3[i];
    for (int i = 0; i < 6; ++i) x[i] = q[i] + full * v3[i];
    forward_dynamics(plant, friction, x, v4, tau, ws, a4);
    for (int i = 0; i < 6; ++i) {
      q[i] = q[i] + sixth * (((qd[i] + two * v2[i]) + two * v3[i]) + v4[i]);
      qd[i] = qd[i] + sixth * (((a1[i] + two * a2[i]) + two * a3[i]) + a4[i]);
    }
  }
}

/// Simulator::joint_limit_excursion: std::max / std::min as (a < b) selects.
template <class T>
inline T joint_limit_excursion(const KernelModel& model, const T* q) {
  constexpr double kTwoPi = 2 * 3.141592653589793;
  T worst(0.0);
  for (int j = 0; j < 6; ++j) {
    T best(INFINITY);
    for (int turns = -2; turns <= 2; ++turns) {
      const T shifted = q[j] + T(turns * kTwoPi);
      // std::max({a, b, 0}): the first largest.
      T outside = T(model.q_min[j]) - shifted;
      const T above = shifted - T(model.q_max[j]);
      outside = select(outside < above, above, outside);
      outside = select(outside < T(0.0), T(0.0), outside);
      best = select(outside < best, outside, best);  // std::min(best, outside)
    }
    worst = select(worst < best, best, worst);  // std::max(worst, best)
  }
  return worst;
}

template <class T>
inline MaskOf<T> all_finite(const T* v) {
  MaskOf<T> finite = (v[0] - v[0]) == T(0.0);
  for (int i = 1; i < 6; ++i) finite = finite & ((v[i] - v[i]) == T(0.0));
  return finite;
}

template <class T>
struct RunScratch {
  ControllerScratch<T> controller;
  DynamicsScratch<T> plant;
  VelocityEstimator<T> velocity;
  TorqueDelay<T> delay;
};

/// One recorded instant of a run (trace, T = double): the true state at t_s, and what the
/// controller measured, estimated and commanded, and the torque applied, over the period that
/// ends at t_s (at t = 0: the measurement of step 0, no torque).
template <class T>
struct TracePoint {
  double t_s;
  const double* desired;  ///< desired position [m]
  V3<T> actual;           ///< the plant's end-effector position [m]
  const T *q, *qd, *q_measured, *qd_estimated, *tau_commanded, *tau_applied;
};

/// The run's observer when nobody records: every call compiles away.
struct NoTrace {
  static constexpr bool kEnabled = false;
  [[nodiscard]] std::size_t stride() const { return 0; }
  template <class T>
  void record(const TracePoint<T>&) {}
};

/// The desired motion of servo step `step`: the simulator's table, or computed into `buffer`
/// for a run too long to tabulate (the same values either way).
inline const DesiredPoint& desired_point(const RunInputs& in, std::size_t step,
                                         DesiredPoint& buffer) {
  if (in.desired != nullptr) return in.desired[step];
  in.desired_at(in.desired_context, step, buffer);
  return buffer;
}

/// Simulator::run for LaneTraits<T>::kLanes gain sets at once (gains[k * 12 ..] for lane k):
/// the closed loop, written once. With T = double it is Simulator::run itself; `trace` (one
/// lane only) receives t = 0 and every error sample, or every servo step when
/// every trace.stride() servo steps when that is not 0.
/// A lane that stops is frozen: its outcome is kept, and its state is reset to the initial
/// state so that it computes ordinary numbers (no NaN or subnormal slow paths) until all stop.
template <class T, class Trace = NoTrace>
inline void run(const RunInputs& in, const double* gains, RunScratch<T>& ws, LaneOutcome* out,
                Trace&& trace = Trace{}) {
  using Tr = LaneTraits<T>;
  constexpr int kLanes = Tr::kLanes;
  constexpr bool kTrace = std::remove_reference_t<Trace>::kEnabled;
  static_assert(!kTrace || kLanes == 1, "a trace records one lane");
  using Mask = MaskOf<T>;
  const ServoInputs& servo = in.servo;
  T kv[6], kp[6];
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < kLanes; ++k) {
      Tr::set(kv[i], k, gains[k * kGainValues + i]);
      Tr::set(kp[i], k, gains[k * kGainValues + 6 + i]);
    }
  }
  // q, qd: the plant's state; q_measured, qd_estimated: what the controller computes from;
  // requested: its torque; commanded: after the clip, on its way through the delay; tau: the
  // torque applied over the period.
  T q[6], qd[6], tau[6], requested[6], commanded[6], q_measured[6], qd_estimated[6];
  T peak[6], saturated[6];
  for (int i = 0; i < 6; ++i) {
    q[i] = T(in.initial_q[i]);
    qd[i] = T(0.0);
    tau[i] = T(0.0);
    requested[i] = T(0.0);
    commanded[i] = T(0.0);
    peak[i] = T(0.0);
    saturated[i] = T(0.0);
  }
  double noise_buffer[6];
  // Without a measurement stage the controller reads the plant's angles themselves.
  const T* const angles = servo.measure ? q_measured : q;
  const auto measure = [&](std::size_t step) {
    if (servo.measure) {
      measure_angles(servo, noise_at_step(servo, step, noise_buffer), q, q_measured);
    } else if constexpr (kTrace) {
      for (int i = 0; i < 6; ++i) q_measured[i] = q[i];
    }
  };
  measure(0);
  ws.velocity.start(angles);
  for (int i = 0; i < 6; ++i) qd_estimated[i] = qd[i];
  if (servo.delay_periods > 0) ws.delay.start();
  const double period = in.servo_period_s;
  T error_sum(0.0), square_sum(0.0), max_error(0.0);
  const T start_excursion = joint_limit_excursion(*in.plant, q);
  T max_excursion = start_excursion;
  for (int k = 0; k < kLanes; ++k) {
    out[k] = LaneOutcome{};
    out[k].reason = DivergenceReason::None;
  }
  const auto record = [&](double t_s, const double* desired, const V3<T>& actual) {
    if constexpr (kTrace) {
      trace.record(TracePoint<T>{t_s, desired, actual, q, qd, q_measured, qd_estimated,
                                 requested, tau});
    }
  };
  if constexpr (kTrace) {
    // At t = 0 the arm is at the path's start (IK): the actual position is the desired one.
    DesiredPoint buffer;
    const DesiredPoint& start = desired_point(in, 0, buffer);
    record(0.0, start.position, broadcast<T>(start.position));
  }
  Mask active = Tr::all_true();
  const auto stop = [&](const Mask& which, DivergenceReason reason, double t) {
    for (int k = 0; k < kLanes; ++k) {
      if (Tr::get(which, k)) {
        out[k].reason = reason;
        out[k].stop_time_s = t;
      }
    }
    active = active & !which;
  };
  if (in.enforce_joint_limits) {
    stop(active & (max_excursion > T(0.0)), DivergenceReason::JointLimit, 0.0);
  }
  int samples = 0;
  const KernelModel& plant = *in.plant;
  DesiredPoint desired_buffer;  // used only for a run too long to tabulate
  for (std::size_t step = 0; step < in.servo_steps && any_of(active); ++step) {
    const double t = static_cast<double>(step) * period;
    // Measure (step 0's measurement is taken above), estimate, control, clip, delay.
    if (step > 0) measure(step);
    const T* velocity = qd;
    if (servo.velocity != VelocityEstimate::Exact) {
      ws.velocity.estimate(servo, period, angles, qd_estimated);
      velocity = qd_estimated;
    } else if constexpr (kTrace) {
      for (int i = 0; i < 6; ++i) qd_estimated[i] = qd[i];
    }
    // The ideal loop applies the controller's torque as it is: written straight into tau.
    const bool direct = servo.delay_periods == 0 && !servo.limit_torque;
    T* const request = direct ? tau : requested;
    T position_norm;
    const Mask singular = control(in, angles, velocity, desired_point(in, step, desired_buffer),
                                  kv, kp, ws.controller, request, position_norm);
    stop(active & singular, DivergenceReason::SingularJacobian, t);
    stop(active & !(position_norm <= T(in.divergence_bound_m)), DivergenceReason::ErrorBound, t);
    if (!any_of(active)) break;
    for (int i = 0; i < 6; ++i) {
      const T magnitude = kabs(request[i]);
      peak[i] = select(active & (peak[i] < magnitude), magnitude, peak[i]);
    }
    if (!direct) {
      T* const held = servo.delay_periods > 0 ? commanded : tau;
      for (int i = 0; i < 6; ++i) held[i] = requested[i];
      if (servo.limit_torque) clip_torque(servo, active, held, saturated);
      if (servo.delay_periods > 0) ws.delay.pass(servo.delay_periods, step, commanded, tau);
    } else if constexpr (kTrace) {
      for (int i = 0; i < 6; ++i) requested[i] = tau[i];
    }
    integrate(in, q, qd, tau, in.shared_kinematics ? &ws.controller.dynamics.frames : nullptr,
              ws.plant);
    for (int k = 0; k < kLanes; ++k) {
      if (Tr::get(active, k)) out[k].steps = step + 1;
    }
    const double t_next = static_cast<double>(step + 1) * period;
    stop(active & !(all_finite(q) & all_finite(qd)), DivergenceReason::NonFiniteState, t_next);
    const T excursion = joint_limit_excursion(plant, q);
    const Mask larger = active & (max_excursion < excursion);
    max_excursion = select(larger, excursion, max_excursion);
    if (in.enforce_joint_limits) {
      stop(active & (excursion > T(0.0)), DivergenceReason::JointLimit, t_next);
    }
    if constexpr (kLanes > 1) {
      // Frozen lanes restart from the initial state (their results are already kept).
      for (int i = 0; i < 6; ++i) {
        q[i] = select(active, q[i], T(in.initial_q[i]));
        qd[i] = select(active, qd[i], T(0.0));
      }
    }
    if (!any_of(active)) break;
    const bool sample = (step + 1) % in.steps_per_sample == 0;
    bool traced = false;
    if constexpr (kTrace) {
      const std::size_t stride = trace.stride();
      traced = stride == 0 ? sample : (step + 1) % stride == 0;
    }
    if (!sample && !traced) continue;

    const DesiredPoint& desired = desired_point(in, step + 1, desired_buffer);
    DynamicsScratch<T>& dyn = ws.controller.dynamics;
    joint_trig(plant, q, dyn.trig);
    forward_kinematics(plant, dyn.trig, dyn.frames);
    if (traced) record(t_next, desired.position, dyn.frames.ee_position);
    if (!sample) continue;
    const V3<T> position_error = broadcast<T>(desired.position) - dyn.frames.ee_position;
    const T squared = dot(position_error, position_error);
    const T norm = ksqrt(squared);
    T measure_value = norm;
    if (in.error_measure == ErrorMeasure::Pose) {
      const V3<T> rotation_error = orientation_error(dyn.frames.ee_rotation, in.orientation);
      measure_value = ksqrt(squared + dot(rotation_error, rotation_error));
    }
    error_sum = select(active, error_sum + measure_value, error_sum);
    square_sum = select(active, square_sum + norm * norm, square_sum);
    max_error = select(active & (max_error < norm), norm, max_error);
    ++samples;
    for (int k = 0; k < kLanes; ++k) {
      if (Tr::get(active, k)) out[k].samples = samples;
    }
  }
  for (int k = 0; k < kLanes; ++k) {
    out[k].error_sum = Tr::get(error_sum, k);
    out[k].square_sum = Tr::get(square_sum, k);
    out[k].max_error_m = Tr::get(max_error, k);
    out[k].max_excursion_rad = Tr::get(max_excursion, k);
    for (int i = 0; i < 6; ++i) {
      out[k].peak_torque_nm[i] = Tr::get(peak[i], k);
      out[k].saturated_steps[i] = Tr::get(saturated[i], k);
    }
  }
}

}  // namespace vssga::sim::detail::VSSGA_KERNEL_NS
