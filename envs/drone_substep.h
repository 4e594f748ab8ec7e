// The drone's Euler substep for kLanes agents side by side (DroneEnv::integrate runs one lane,
// next_positions sixteen). Its file is compiled without floating-point contraction: every
// product and sum is rounded as written, std::fma where one is fused, so both callers get the
// same bits in every build.
#pragma once

namespace camx {

struct DroneLanes {
  static constexpr int kLanes = 16;
  float p[3][kLanes], v[3][kLanes], ang[3][kLanes];      // position, velocity, roll / pitch / yaw
  float f[kLanes], rate[3][kLanes];                      // thrust and angle rates (4 x clipped a)
  float sr[kLanes], cr[kLanes], sp[kLanes], cp[kLanes];  // sin / cos of roll and pitch
};
// (every lane is computed: a caller with fewer agents fills the rest with copies)

// one substep of every lane from the substep's starting state and its sines and cosines:
// positions by the velocities, velocities by the accelerations (clipped to +-1), angles by the
// rates (clipped to +-pi/2); raw (optional) gets the velocities [0..2] and angles [3..5] before
// their clips
void drone_substep(DroneLanes& s, float (*raw)[DroneLanes::kLanes] = nullptr);

}  // namespace camx
