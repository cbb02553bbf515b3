#pragma once
/// sin and cos of one angle in one call, computed by this header's own code rather than libm.
///
/// Why: the dynamics need one sin/cos pair per joint per state (six per RNE call), and libm's
/// sincos was about 40% of an RNE call. This version is about three times cheaper, and because
/// it is plain IEEE arithmetic (no run-time dispatch to an FMA variant, as glibc does), it gives
/// the same bits on every x86-64 machine in the portable flavour.
///
/// Accuracy: within 2 ulp of the exact values for |x| < 1e5 rad (tested against libm); larger or
/// non-finite arguments fall back to std::sin/std::cos.

#include <cmath>

namespace vssga::sim {

struct SinCos {
  double sin;
  double cos;
};

[[nodiscard]] inline SinCos sin_cos(double x) noexcept {
  if (!(std::abs(x) < 1e5)) return {std::sin(x), std::cos(x)};
  // Cody-Waite reduction x = k pi/2 + r, |r| <= pi/4: pi/2 split into two 33-bit parts and a
  // tail, so k * part is exact for |k| < 2^20.
  constexpr double kTwoOverPi = 0.6366197723675814;
  constexpr double kHalfPiHi = 1.5707963267341256;
  constexpr double kHalfPiMid = 6.077100506303966e-11;
  constexpr double kHalfPiLo = 2.0222662487959506e-21;
  const double scaled = x * kTwoOverPi;
  const auto k = static_cast<long long>(scaled + (scaled >= 0 ? 0.5 : -0.5));
  const double kd = static_cast<double>(k);
  const double r = ((x - kd * kHalfPiHi) - kd * kHalfPiMid) - kd * kHalfPiLo;
  const double r2 = r * r;
  // Taylor series to r^17 and r^18: the first omitted terms are below 1e-19 for |r| <= pi/4.
  const double s = r + r * r2 *
                           (-0.16666666666666666 +
                            r2 * (0.008333333333333333 +
                                  r2 * (-0.0001984126984126984 +
                                        r2 * (2.7557319223985893e-06 +
                                              r2 * (-2.505210838544172e-08 +
                                                    r2 * (1.6059043836821613e-10 +
                                                          r2 * (-7.647163731819816e-13 +
                                                                r2 * 2.8114572543455206e-15)))))));
  const double c =
      1.0 +
      r2 * (-0.5 + r2 * (0.041666666666666664 +
                         r2 * (-0.001388888888888889 +
                               r2 * (2.48015873015873e-05 +
                                     r2 * (-2.755731922398589e-07 +
                                           r2 * (2.08767569878681e-09 +
                                                 r2 * (-1.1470745597729725e-11 +
                                                       r2 * (4.779477332387385e-14 +
                                                             r2 * -1.5619206968586225e-16))))))));
  switch (k & 3) {
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

}  // namespace vssga::sim
