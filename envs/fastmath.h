// Branch-free elementary functions for loops over candidate arrays (they vectorise).
#pragma once

#include <cmath>

namespace camx {

// sin and cos of x for |x| < 1e4, absolute error below 1e-6 (range reduction by pi/2 in three
// parts, minimax polynomials on [-pi/4, pi/4]).
inline void sincos_fast(float x, float& s, float& c) {
  const float q = std::floor(x * 0.636619772367581343f + 0.5f);
  // the quadrant q mod 4 in float arithmetic (a float-to-int conversion keeps loops scalar)
  const float quad = q - 4.0f * std::floor(q * 0.25f);
  float r = x - q * 1.5703125f;
  r = r - q * 4.837512969970703125e-4f;
  r = r - q * 7.54978995489188216e-8f;
  const float r2 = r * r;
  const float sr =
      r + r * r2 * (-1.6666654611e-1f + r2 * (8.3321608736e-3f + r2 * -1.9515295891e-4f));
  const float cr =
      1.0f - 0.5f * r2 +
      r2 * r2 *
          (4.166664568298827e-2f + r2 * (-1.388731625493765e-3f + r2 * 2.443315711809948e-5f));
  const bool odd = quad == 1.0f || quad == 3.0f;
  const float s0 = odd ? cr : sr;
  const float c0 = odd ? sr : cr;
  s = quad >= 2.0f ? -s0 : s0;
  c = (quad == 1.0f || quad == 2.0f) ? -c0 : c0;
}

// atan2(y, x) for finite y, x, absolute error below 1e-6 (FastMath checks it against double
// atan2; 0 at the origin). Octant reduction to |t| <= tan(pi/8), an odd polynomial there.
inline float atan2_fast(float y, float x) {
  constexpr float kPi = 3.14159265358979323846f, kHalfPi = 1.57079632679489661923f;
  constexpr float kQuarterPi = 0.78539816339744830962f, kTanEighthPi = 0.41421356237309504880f;
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  const float z = hi > 0.0f ? lo / hi : 0.0f;  // in [0, 1]
  const bool upper = z > kTanEighthPi;
  const float t = upper ? (z - 1.0f) / (z + 1.0f) : z;
  const float s = t * t;
  const float p =
      1.0f + s * (-0.3333290219f + s * (0.1997694075f + s * (-0.1387271732f + s * 0.0804271400f)));
  float r = (upper ? kQuarterPi : 0.0f) + t * p;  // atan(lo / hi) in [0, pi/4]
  r = ay > ax ? kHalfPi - r : r;
  r = x < 0.0f ? kPi - r : r;
  return y < 0.0f ? -r : r;
}

}  // namespace camx
