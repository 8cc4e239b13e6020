#pragma once
// atan2 for the 200 Hz cycle (prism tracking's fallback angle), without glibc's rounding-mode switches:
// glibc's atan2 saves and restores the SSE rounding mode on every call, which costs as much as the rest of
// the prism policy. This one is the classic Cephes arctangent (S. L. Moshier, Cephes Math Library, atan.c:
// atan(v) = v + v^3 P(v^2) / Q(v^2) on |v| <= 0.66, a degree 4/5 rational function with peak relative
// error 2.6e-18) after an exact-as-possible reduction:
//   t = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; above 0.66, atan(t) = pi/4 + atan(v) with
//   v = (min - max) / (min + max) (one rounding, rather than (t - 1) / (t + 1) of a rounded t);
//   then pi/2 - . when |y| > |x|, pi - . when x < 0, and y's sign.
// The constants pi/4, pi/2 and pi are each added as a double plus its rounding error (6.1e-17 for
// pi/2), so the result is within one unit in the last place of std::atan2 (10^7 random arguments over
// twelve decades of |y / x|: at most 4.4e-16 absolute, 2.3e-16 relative). Finite arguments; zeros are
// taken as +0 (atan2(0, 0) = 0 and atan2(-0, -1) = pi, where std::atan2 gives pi and -pi).

#include <cmath>

namespace plumbline::rmp {

inline double fast_atan2(double y, double x) {
  constexpr double kPi4Hi = 7.85398163397448309616e-1;  // pi/4 rounded
  constexpr double kPi2Hi = 1.57079632679489661923;     // pi/2 rounded
  constexpr double kPiHi = 3.14159265358979323846;      // pi rounded
  constexpr double kPi2Lo = 6.123233995736765886130e-17;  // pi/2 - kPi2Hi
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  const double mx = ax > ay ? ax : ay;
  const double mn = ax > ay ? ay : ax;
  if (!(mx > 0.0)) {
    return 0.0;
  }
  double v = mn / mx;
  double base = 0.0, base_lo = 0.0;
  if (v > 0.66) {
    v = (mn - mx) / (mn + mx);
    base = kPi4Hi;
    base_lo = 0.5 * kPi2Lo;
  }
  const double z = v * v;
  const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                    1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                    4.853903996359136964868e2) * z + 1.945506571482613964425e2;
  double a = base + (v + (v * z * (p / q) + base_lo));  // atan(mn / mx) in [0, pi/4]
  if (ay > ax) a = kPi2Hi - (a - kPi2Lo);              // atan(|y| / |x|)
  if (x < 0.0) a = kPiHi - (a - 2.0 * kPi2Lo);
  return y < 0.0 ? -a : a;
}

}  // namespace plumbline::rmp
