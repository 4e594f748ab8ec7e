#include "envs/drone_substep.h"

#include <cmath>
#include <numbers>

namespace camx {

namespace {
constexpr float kDt = 0.01f, kGravity = 0.98f;
constexpr float kHalfPi = std::numbers::pi_v<float> / 2;
float clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

// The fused operations are those the substep had when the compiler contracted it inside
// integrate (x, vx and vz updates; not vy, the vertical acceleration or the angles), so the
// dynamics, and every result measured with them, are unchanged.
void drone_substep(DroneLanes& s, float (*raw)[DroneLanes::kLanes]) {
  constexpr int L = DroneLanes::kLanes;
  float acc[3][L], v[3][L], q[3][L];
  for (int l = 0; l < L; ++l) {
    acc[0][l] = -s.sp[l] * s.f[l];
    acc[1][l] = s.cp[l] * s.sr[l] * s.f[l];
    acc[2][l] = kGravity - s.cp[l] * s.cr[l] * s.f[l];
  }
  for (int d = 0; d < 3; ++d)
    for (int l = 0; l < L; ++l) s.p[d][l] = std::fma(kDt, s.v[d][l], s.p[d][l]);
  for (int l = 0; l < L; ++l) {
    v[0][l] = std::fma(kDt, acc[0][l], s.v[0][l]);
    v[1][l] = s.v[1][l] + kDt * acc[1][l];
    v[2][l] = std::fma(kDt, acc[2][l], s.v[2][l]);
  }
  for (int d = 0; d < 3; ++d)
    for (int l = 0; l < L; ++l) q[d][l] = s.ang[d][l] + kDt * s.rate[d][l];
  if (raw) {
    for (int d = 0; d < 3; ++d)
      for (int l = 0; l < L; ++l) raw[d][l] = v[d][l], raw[3 + d][l] = q[d][l];
  }
  for (int d = 0; d < 3; ++d) {
    for (int l = 0; l < L; ++l) {
      s.v[d][l] = clamp(v[d][l], -1.0f, 1.0f);
      s.ang[d][l] = clamp(q[d][l], -kHalfPi, kHalfPi);
    }
  }
}

}  // namespace camx
