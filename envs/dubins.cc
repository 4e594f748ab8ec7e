#include "envs/dubins.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "envs/fastmath.h"
#include "envs/planar.h"
#include "envs/swarm_scene.h"

namespace camx {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float clamp1(float a) { return a < -1.0f ? -1.0f : (a > 1.0f ? 1.0f : a); }

}  // namespace

DubinsEnv::DubinsEnv() {
  swarm_spec(spec_);
  spec_.name = "dubins";
  spec_.state_dim = 4;
  spec_.pos_dim = 2;
  spec_.action_dim = 2;
  spec_.edge_dim = 11;
  spec_.min_goal_dist = 1;
  spec_.state_names = {"x", "y", "v", "theta"};
  spec_.state_reach = {0.5f, 0.5f, 0.5f, 3.14159265f};
  spec_.action_names = {"accel", "turn"};
  spec_.velocity = true;
  // at its top speed, 1
  spec_.cruise_speed = kDt;
}

Episode DubinsEnv::make_episode(const std::vector<float>& x, const std::vector<float>& y,
                                const std::vector<float>& v, const std::vector<float>& theta,
                                const std::vector<float>& ox, const std::vector<float>& oy,
                                float map_size, float radius) {
  std::vector<float> state;
  for (const auto* row : {&x, &y, &v, &theta}) state.insert(state.end(), row->begin(), row->end());
  return assemble_episode(4, 2, std::move(state), ox, oy, map_size, radius);
}

Result<Episode> DubinsEnv::make_scene(const SceneParams& params, uint64_t case_seed) const {
  if (auto st = validate_scene_params(params); !st) return st.error();
  Stream rng(case_seed, 0, 0, 0, StreamPurpose::kScene);
  auto layout = generate_swarm_layout(params, rng);
  if (!layout) return layout.error();
  // headings uniform in [-pi, pi); evaluation starts at rest, training at speeds U(0, 1) so
  // that the model sees fast approaches (braking from full speed takes 0.525) on the small
  // training maps
  std::vector<float> theta(params.agents), v(params.agents, 0.0f);
  for (float& t : theta) t = rng.uniform(-kPi, kPi);
  if (params.setting == "train")
    for (float& s : v) s = rng.uniform(0.0f, 1.0f);
  Episode ep = make_episode(layout->start_x, layout->start_y, v, theta, layout->obs_x,
                            layout->obs_y, static_cast<float>(params.size), spec_.radius);
  std::copy(layout->goal_x.begin(), layout->goal_x.end(), ep.goal.begin());
  std::copy(layout->goal_y.begin(), layout->goal_y.end(), ep.goal.begin() + ep.n_agents);
  return ep;
}

namespace {

// a dynamic Dubins agent's own edge features [v, sin theta, cos theta], Jacobian (3 x 4)
void dubins_own(const float* s, float* f, float* d) {
  f[0] = s[DubinsEnv::kV];
  f[1] = std::sin(s[DubinsEnv::kTheta]);
  f[2] = std::cos(s[DubinsEnv::kTheta]);
  if (d) {
    d[DubinsEnv::kV] = 1.0f;
    d[4 + DubinsEnv::kTheta] = f[2];
    d[8 + DubinsEnv::kTheta] = -f[1];
  }
}

}  // namespace

bool DubinsEnv::edge_features(EdgeType type, const float* r, const float* s, float* out, float* dr,
                              float* ds) const {
  planar_edge(11, 4, 3, dubins_own, type, r, s, out, dr, ds);
  return true;
}

bool DubinsEnv::step_agent(const float* s, const float* a, float* next, float* jac) const {
  const float turn = clamp1(a[1]), accel = clamp1(a[0]);
  next[kTheta] = std::remainder(s[kTheta] + kTurn * turn, 2.0f * kPi);
  const float v = s[kV] + kAccel * accel;
  next[kV] = std::clamp(v, 0.0f, 1.0f);
  const float c = std::cos(next[kTheta]), sn = std::sin(next[kTheta]);
  next[kX] = s[kX] + kDt * next[kV] * c;
  next[kY] = s[kY] + kDt * next[kV] * sn;
  if (jac) {
    // rows x, y, v, theta; columns accel, turn
    const float dv = (a[0] < -1.0f || a[0] > 1.0f || v < 0.0f || v > 1.0f) ? 0.0f : kAccel;
    const float dth = (a[1] < -1.0f || a[1] > 1.0f) ? 0.0f : kTurn;
    jac[2 * kTheta] = 0.0f;
    jac[2 * kTheta + 1] = dth;
    jac[2 * kV] = dv;
    jac[2 * kV + 1] = 0.0f;
    jac[2 * kX] = kDt * c * dv;
    jac[2 * kX + 1] = -kDt * next[kV] * sn * dth;
    jac[2 * kY] = kDt * sn * dv;
    jac[2 * kY + 1] = kDt * next[kV] * c * dth;
  }
  return true;
}

void DubinsEnv::build_topology(const Episode& ep, SwarmGraph& g, EnvScratch& s) const {
  build_planar_topology(spec_, ep, ep.var(kX), ep.var(kY), nullptr, g, s);
}

// the features edge_features writes (called directly, not through the vtable)
void DubinsEnv::write_features(const Episode& ep, const SwarmGraph& g, float* out) const {
  write_planar_features(spec_, ep, g, out,
                        [this](EdgeType type, const float* r, const float* s, float* f) {
                          DubinsEnv::edge_features(type, r, s, f, nullptr, nullptr);
                        });
}

// candidate => next position (and heading), as step() moves the agent
static inline void dubins_next(float x, float y, float v, float th, const float* a, float& nx,
                               float& ny, float& nth) {
  nth = th + DubinsEnv::kTurn * clamp1(a[1]);
  float nv = v + DubinsEnv::kAccel * clamp1(a[0]);
  nv = nv < 0.0f ? 0.0f : (nv > 1.0f ? 1.0f : nv);
  float st, ct;
  sincos_fast(nth, st, ct);
  nx = x + DubinsEnv::kDt * nv * ct;
  ny = y + DubinsEnv::kDt * nv * st;
}

void DubinsEnv::preference(const Episode& ep, int i, const float* a, int n, float* cost) const {
  const float x = ep.var(kX)[i], y = ep.var(kY)[i], v = ep.var(kV)[i], th = ep.var(kTheta)[i];
  const float gx = ep.goal_dim(0)[i], gy = ep.goal_dim(1)[i];
  for (int j = 0; j < n; ++j) {
    float nx, ny, nth;
    dubins_next(x, y, v, th, a + 2 * j, nx, ny, nth);
    const float dx = nx - gx, dy = ny - gy;
    // |wrap(theta' - bearing to the goal)|
    const float off = std::remainder(nth - std::atan2(gy - ny, gx - nx), 2.0f * kPi);
    cost[j] = dx * dx + dy * dy + kHeadingWeight * std::abs(off);
  }
}

// preference with atan2_fast and a float wrap: the loop vectorises. The bound covers the
// estimate's own errors (atan2_fast 3e-7, libm's atan2f 1-2 ulp, the roundings of the angle
// difference and its wrap: 5e-6 rad in all) and those of next positions computed with the same
// formulas rounded or fused differently (a few ulp of the coordinates, or 2e-8 when the speed
// clamps to 0 and the position stays; they move the squared distance by up to 4 r times their
// size and the bearing by twice their size over r, r the distance to the goal), with a factor 2
// to spare. Candidates so near the goal that the bearing could be off by more than 0.05 get
// preference's exact cost.
bool DubinsEnv::preference_estimate(const Episode& ep, int i, const float* a, int n, float* cost,
                                    float* err) const {
  const float x = ep.var(kX)[i], y = ep.var(kY)[i], v = ep.var(kV)[i], th = ep.var(kTheta)[i];
  const float gx = ep.goal_dim(0)[i], gy = ep.goal_dim(1)[i];
  const float moved_err = 0x1p-21f * (std::max(std::abs(x), std::abs(y)) + 2.0f) + 1e-7f;
  constexpr float kTwoPi = 2.0f * kPi, kInvTwoPi = 1.0f / kTwoPi;
  for (int j = 0; j < n; ++j) {
    float nx, ny, nth;
    dubins_next(x, y, v, th, a + 2 * j, nx, ny, nth);
    const float nv = std::clamp(v + kAccel * clamp1(a[2 * j]), 0.0f, 1.0f);
    const float pos_err = nv == 0.0f ? 2e-8f : moved_err;
    const float dx = nx - gx, dy = ny - gy;
    const float u = nth - atan2_fast(gy - ny, gx - nx);
    const float off = u - kTwoPi * std::floor(u * kInvTwoPi + 0.5f);
    const float d2 = dx * dx + dy * dy, r = std::sqrt(d2);
    cost[j] = d2 + kHeadingWeight * std::abs(off);
    // NaN marks the near ones
    err[j] = r < 40.0f * pos_err
                 ? std::numeric_limits<float>::quiet_NaN()
                 : 2.0f * (4.0f * r * pos_err + pos_err * pos_err +
                           kHeadingWeight * (5e-6f + 2.0f * pos_err / r) + 0x1p-20f * cost[j]);
  }
  constexpr int kChunk = 64;
  float near_a[2 * kChunk], near_cost[kChunk];
  int near_j[kChunk];
  for (int j0 = 0; j0 < n;) {
    int m = 0;
    for (; j0 < n && m < kChunk; ++j0) {
      if (err[j0] == err[j0]) continue;
      near_a[2 * m] = a[2 * j0], near_a[2 * m + 1] = a[2 * j0 + 1];
      near_j[m++] = j0;
    }
    preference(ep, i, near_a, m, near_cost);
    for (int k = 0; k < m; ++k) cost[near_j[k]] = near_cost[k], err[near_j[k]] = 0.0f;
  }
  // NaN fails the comparison: no estimate
  const Eigen::Map<const Eigen::ArrayXf> c(cost, n), e(err, n);
  return ((c + e) < 1e30f).all();
}

bool DubinsEnv::velocity(const Episode& ep, int i, float* v) const {
  const float th = ep.var(kTheta)[i], s = kDt * ep.var(kV)[i];
  v[0] = s * std::cos(th);
  v[1] = s * std::sin(th);
  return true;
}

void DubinsEnv::next_positions(const Episode& ep, int i, const float* a, int n, float* pos) const {
  const float x = ep.var(kX)[i], y = ep.var(kY)[i], v = ep.var(kV)[i], th = ep.var(kTheta)[i];
  for (int j = 0; j < n; ++j) {
    float nth;
    dubins_next(x, y, v, th, a + 2 * j, pos[2 * j], pos[2 * j + 1], nth);
  }
}

void DubinsEnv::step(Episode& ep, const float* a) const {
  float* x = ep.var(kX);
  float* y = ep.var(kY);
  float* v = ep.var(kV);
  float* th = ep.var(kTheta);
  for (int i = 0; i < ep.n_agents; ++i) {
    const float s[4] = {x[i], y[i], v[i], th[i]};
    float next[4];
    DubinsEnv::step_agent(s, a + 2 * i, next, nullptr);
    x[i] = next[kX];
    y[i] = next[kY];
    v[i] = next[kV];
    th[i] = next[kTheta];
  }
}

void DubinsEnv::check(const Episode& ep, uint8_t* danger, uint8_t* at_goal, EnvScratch& s) const {
  check_planar(spec_, ep, ep.var(kX), ep.var(kY), nullptr, danger, at_goal, s);
}

bool DubinsEnv::penetration(const Episode& ep, float* depth, EnvScratch& s) const {
  penetration_planar(spec_, ep, ep.var(kX), ep.var(kY), nullptr, depth, s);
  return true;
}

bool DubinsEnv::contacts(const Episode& ep, uint8_t* with_agent, uint8_t* with_obstacle,
                         EnvScratch& s) const {
  contacts_planar(spec_, ep, ep.var(kX), ep.var(kY), nullptr, with_agent, with_obstacle, s);
  return true;
}

}  // namespace camx
