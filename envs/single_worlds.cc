// The point world and the single-agent dynamic Dubins (core/single_world.h, envs/single_worlds.h).
//
// SPEC gives the point world's start (0, -1.7), goal (0, 1.7) and "three rectangles" but not
// their sizes; camx's layout: two bars at y = -0.5 leaving a gap of 0.5 around x = 0, and a
// block above the gap to the left of the straight line, so that trajectories from the
// dubins variant's starts x in U(-0.3, 0.3) meet the bars and must steer into the gap.
#include "envs/single_worlds.h"

#include <cmath>
#include <numbers>

#include "envs/dubins.h"

namespace camx {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float clamp1(float a) { return a < -1.0f ? -1.0f : (a > 1.0f ? 1.0f : a); }

const std::vector<Rect>& three_rectangles() {
  static const std::vector<Rect> r = {
      {-0.775f, -0.5f, 0.525f, 0.15f},  // x in [-1.3, -0.25], y in [-0.65, -0.35]
      {0.775f, -0.5f, 0.525f, 0.15f},   // x in [0.25, 1.3]
      {-0.55f, 0.8f, 0.35f, 0.2f},      // x in [-0.9, -0.2], y in [0.6, 1.0]
  };
  return r;
}

// single integrator: p += 0.05 a
class PointWorld : public SingleWorld {
 public:
  static constexpr float kStep = 0.05f;
  PointWorld() {
    name = "point";
    state_dim = 2;
    action_dim = 2;
    feature_dim = 2;
    state_names = {"x", "y"};
    action_names = {"vx", "vy"};
    rects = three_rectangles();
  }
  void features(const float* x, float* f) const override {
    f[0] = x[0];
    f[1] = x[1];
  }
  void step(const float* x, const float* a, float* next) const override {
    next[0] = x[0] + kStep * clamp1(a[0]);
    next[1] = x[1] + kStep * clamp1(a[1]);
  }
  float preference(const float* x, const float* a, const float* g) const override {
    float n[2];
    step(x, a, n);
    const float dx = n[0] - g[0], dy = n[1] - g[1];
    return dx * dx + dy * dy;
  }
  void evaluation_start(Stream&, float* x) const override {
    x[0] = 0.0f;
    x[1] = -1.7f;
  }
  void training_state(Stream& rng, float* x) const override { free_point(rng, x); }
};

// dynamic Dubins (x, y, v, theta) with the swarm env's dynamics and preference
class DubinsSingleWorld : public SingleWorld {
 public:
  DubinsSingleWorld() {
    name = "dubins-single";
    state_dim = 4;
    action_dim = 2;
    feature_dim = 5;
    state_names = {"x", "y", "v", "theta"};
    action_names = {"accel", "turn"};
    rects = three_rectangles();
  }
  void features(const float* x, float* f) const override {
    f[0] = x[0];
    f[1] = x[1];
    f[2] = x[2];
    f[3] = std::sin(x[3]);
    f[4] = std::cos(x[3]);
  }
  void step(const float* x, const float* a, float* n) const override {
    n[3] = std::remainder(x[3] + DubinsEnv::kTurn * clamp1(a[1]), 2.0f * kPi);
    n[2] = std::fmin(std::fmax(x[2] + DubinsEnv::kAccel * clamp1(a[0]), 0.0f), 1.0f);
    n[0] = x[0] + DubinsEnv::kDt * n[2] * std::cos(n[3]);
    n[1] = x[1] + DubinsEnv::kDt * n[2] * std::sin(n[3]);
  }
  float preference(const float* x, const float* a, const float* g) const override {
    float n[4];
    step(x, a, n);
    const float dx = n[0] - g[0], dy = n[1] - g[1];
    const float off = std::remainder(n[3] - std::atan2(g[1] - n[1], g[0] - n[0]), 2.0f * kPi);
    return dx * dx + dy * dy + DubinsEnv::kHeadingWeight * std::abs(off);
  }
  void evaluation_start(Stream& rng, float* x) const override {
    x[0] = rng.uniform(-0.3f, 0.3f);
    x[1] = -1.7f;
    x[2] = 0.0f;
    x[3] = kPi / 2;
  }
  void training_state(Stream& rng, float* x) const override {
    free_point(rng, x);
    x[2] = rng.uniform(0.0f, 1.0f);
    x[3] = rng.uniform(-kPi, kPi);
  }
};

}  // namespace

float rect_distance(const Rect& r, float x, float y) {
  const float dx = std::abs(x - r.cx) - r.hx, dy = std::abs(y - r.cy) - r.hy;
  const float ox = std::fmax(dx, 0.0f), oy = std::fmax(dy, 0.0f);
  return std::sqrt(ox * ox + oy * oy) + std::fmin(std::fmax(dx, dy), 0.0f);
}

bool SingleWorld::danger(const float* x) const {
  for (const Rect& r : rects)
    if (rect_distance(r, x[0], x[1]) < agent_radius) return true;
  return false;
}

bool SingleWorld::at_goal(const float* x, const float* g) const {
  return std::hypot(x[0] - g[0], x[1] - g[1]) < goal_dist;
}

void SingleWorld::free_point(Stream& rng, float* p) const {
  // the rectangles cover a small part of the map: this ends after a few draws
  float x[4] = {0, 0, 0, 0};
  do {
    x[0] = rng.uniform(lo, hi);
    x[1] = rng.uniform(lo, hi);
  } while (danger(x));
  p[0] = x[0];
  p[1] = x[1];
}

const SingleWorld& point_world() {
  static const PointWorld w;
  return w;
}

const SingleWorld& dubins_single_world() {
  static const DubinsSingleWorld w;
  return w;
}

}  // namespace camx
