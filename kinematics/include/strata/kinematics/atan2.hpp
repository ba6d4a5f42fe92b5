#pragma once
// A branch-light atan2 for the closed-form IK's hot path (ik.cpp): glibc's atan2 costs
// ~260 instructions per call (it is correctly rounded), this one ~50 and is within
// ~1 ulp of it (measured in tests/kinematics/test_atan2.cpp). Cephes' rational atan
// (S. Moshier, peak relative error 2.2e-16 on its reduced range) after an octant reduction.
#include <cmath>

namespace strata {

/// atan2(y, x) in [-pi, pi] for finite y, x, within ~1 ulp of std::atan2 and with its signed
/// zeros: fast_atan2(+-0, +0) = +-0, fast_atan2(+-0, -0) = +-pi, fast_atan2(0, 0) = 0 (never NaN).
inline double fast_atan2(double y, double x) {
  // pi/2 ~ kPi2 + kMoreBits (to ~1e-33): the low part keeps the reflections accurate.
  constexpr double kPi = 3.14159265358979323846, kPi2 = kPi / 2, kPi4 = kPi / 4;
  constexpr double kMoreBits = 6.123233995736765886130e-17;
  constexpr double P0 = -8.750608600031904122785e-1, P1 = -1.615753718733365076637e1,
                   P2 = -7.500855792314704667340e1, P3 = -1.228866684490136173410e2,
                   P4 = -6.485021904942025371773e1;
  constexpr double Q0 = 2.485846490142306297962e1, Q1 = 1.650270098316988542046e2,
                   Q2 = 4.328810604912902668951e2, Q3 = 4.853903996359136964868e2,
                   Q4 = 1.945506571482613964425e2;
  const double ax = std::abs(x), ay = std::abs(y);
  // First octant: atan(n / m) with 0 <= n <= m, then reflect.
  const bool swap = ay > ax;
  const double n = swap ? ax : ay, m = swap ? ay : ax;
  // Above tan(~33.4 deg) reduce once more, atan(t) = pi/4 + atan((t - 1) / (t + 1)), computed
  // from n and m directly (one division, no rounding of t first). Cephes' threshold 0.66.
  const bool upper = n > 0.66 * m;
  const double a = upper ? (n - m) / (n + m) : (m > 0 ? n / m : 0.0);
  const double z = a * a;
  const double p = (((P0 * z + P1) * z + P2) * z + P3) * z + P4;
  const double q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
  double r = a + a * (z * p / q);
  if (upper) r = kPi4 + (r + 0.5 * kMoreBits);
  // The reflections' low parts are added last, so that a reflected exact angle (pi/2, pi)
  // rounds like std::atan2's.
  double lo = 0;
  if (swap) r = kPi2 - r, lo = kMoreBits;
  if (std::signbit(x)) r = kPi - r, lo = 2 * kMoreBits - lo;
  return std::copysign(r + lo, y);
}

}  // namespace strata
