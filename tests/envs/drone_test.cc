#include "envs/drone.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "envs/swarm_scene.h"

namespace camx {

namespace {

// one drone at (x, y, z) at rest, level
std::vector<std::vector<float>> at_rest(const std::vector<float>& x, const std::vector<float>& y,
                                        const std::vector<float>& z) {
  std::vector<std::vector<float>> rows(9, std::vector<float>(x.size(), 0.0f));
  rows[0] = x, rows[1] = y, rows[2] = z;
  return rows;
}

}  // namespace

TEST(Drone, HoverThrustHoldsAndTheSubstepsIntegrateTheDynamics) {
  float s[9] = {1, 1, 1, 0, 0, 0, 0, 0, 0};
  const float hover[4] = {0.245f, 0, 0, 0};  // f = 4 a = 0.98 balances gravity
  DroneEnv::integrate(s, hover);
  EXPECT_NEAR(s[DroneEnv::kVz], 0.0f, 1e-6);
  EXPECT_NEAR(s[DroneEnv::kZ], 1.0f, 1e-6);
  // no thrust: vz grows by 0.98 per unit time, 10 substeps of 0.01
  float t[9] = {1, 1, 1, 0, 0, 0, 0, 0, 0};
  const float none[4] = {0, 0, 0, 0};
  DroneEnv::integrate(t, none);
  EXPECT_NEAR(t[DroneEnv::kVz], 0.098f, 1e-5);
  // explicit Euler: z moves by dt * (vz before each substep) = 0.01 * 0.0098 * (0 + ... + 9)
  EXPECT_NEAR(t[DroneEnv::kZ], 1.0f + 0.01f * 0.0098f * 45.0f, 1e-6);
  // rates: roll rate 4 * 1 for 0.1 s, clipped to pi / 2 eventually
  float u[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  const float roll[4] = {0.245f, 1, 0, 0};
  DroneEnv::integrate(u, roll);
  EXPECT_NEAR(u[DroneEnv::kRoll], 0.4f, 1e-5);
  for (int k = 0; k < 10; ++k) DroneEnv::integrate(u, roll);
  EXPECT_FLOAT_EQ(u[DroneEnv::kRoll], std::numbers::pi_v<float> / 2);
  // velocities are clipped to +-1
  float w[9] = {0, 0, 0, 0, 0, 0.99f, 0, 0, 0};
  DroneEnv::integrate(w, none);
  EXPECT_FLOAT_EQ(w[DroneEnv::kVz], 1.0f);
}

// next_positions integrates many candidates side by side: its positions must be integrate's
// bit for bit (the potential field's choice depends on them), also where velocities and angles
// clip and for a count that is not a multiple of the lane width
TEST(Drone, NextPositionsAreIntegratesBitForBit) {
  DroneEnv env;
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float half_pi = std::numbers::pi_v<float> / 2;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::vector<float>> rows(9, std::vector<float>(1));
    for (int v = 0; v < 3; ++v) rows[v][0] = 2.0f + u(gen);
    // velocities near the clip, angles near +-pi/2
    for (int v = 3; v < 6; ++v) rows[v][0] = 0.98f * (u(gen) > 0 ? 1.0f : -1.0f) + 0.02f * u(gen);
    for (int v = 6; v < 9; ++v) rows[v][0] = (half_pi - 0.05f) * u(gen);
    Episode ep = DroneEnv::make_episode(rows, {}, {}, 4.0f, env.spec().radius);
    const int n = 37;
    std::vector<float> a(4 * n), pos(3 * n);
    for (float& x : a) x = 1.3f * u(gen);  // some beyond the +-1 clip
    env.next_positions(ep, 0, a.data(), n, pos.data());
    for (int j = 0; j < n; ++j) {
      float s[9];
      for (int v = 0; v < 9; ++v) s[v] = rows[v][0];
      DroneEnv::integrate(s, a.data() + 4 * j);
      for (int d = 0; d < 3; ++d) {
        ASSERT_EQ(std::bit_cast<uint32_t>(pos[3 * j + d]), std::bit_cast<uint32_t>(s[d]))
            << "trial " << trial << " candidate " << j << " dim " << d;
      }
    }
  }
}

TEST(Drone, PreferenceIsTheDistanceToTheLqrActionWhichSteersToTheGoal) {
  DroneEnv env;
  EXPECT_LT(env.riccati_residual(), 1e-9);
  Episode ep = DroneEnv::make_episode(at_rest({1.0f}, {1.0f}, {1.0f}), {}, {}, 4, 1.5f);
  // at the goal, at rest: the LQR action is hover
  auto u = env.lqr_action(ep, 0);
  EXPECT_NEAR(u[0], 0.245f, 1e-6);
  EXPECT_NEAR(u[1], 0.0f, 1e-6);
  float a[8] = {u[0], u[1], u[2], u[3], 1, 1, 1, 1}, cost[2];
  env.preference(ep, 0, a, 2, cost);
  EXPECT_NEAR(cost[0], 0.0f, 1e-10);
  EXPECT_NEAR(cost[1], (1 - u[0]) * (1 - u[0]) + 3.0f, 1e-5);
  // following the LQR action from 1 m away brings the drone to the goal
  ep.goal = {2.0f, 1.5f, 0.5f};
  for (int k = 0; k < 300; ++k) {
    const auto v = env.lqr_action(ep, 0);
    env.step(ep, v.data());
  }
  EXPECT_NEAR(ep.var(0)[0], 2.0f, 0.05f);
  EXPECT_NEAR(ep.var(1)[0], 1.5f, 0.05f);
  EXPECT_NEAR(ep.var(2)[0], 0.5f, 0.05f);
}

TEST(Drone, EdgesFollowTheTwentyFloatLayoutAndObstaclesAreCylinders) {
  DroneEnv env;
  auto rows = at_rest({1.0f, 1.5f, 1.0f}, {1.0f, 1.2f, 1.0f}, {1.0f, 1.3f, 2.6f});
  rows[DroneEnv::kVx] = {0.1f, 0.2f, 0.0f};
  rows[DroneEnv::kRoll] = {0.3f, -0.2f, 0.0f};
  Episode ep = DroneEnv::make_episode(rows, {1.2f}, {0.8f}, 4, 1.5f);
  SwarmGraph g;
  EnvScratch s;
  env.build_graph(ep, g, s);
  // agent 2 is 1.6 above agent 0: out of its 1.5 radius in 3-D although level with it in xy
  ASSERT_EQ(g.edges_of(0), 2);
  EXPECT_EQ(g.source[0], 1);
  const float* f = g.feature.data();
  EXPECT_EQ(f[0], 1.0f);
  EXPECT_NEAR(f[3], 0.2f, 1e-6);             // v_j
  EXPECT_NEAR(f[6], std::sin(-0.2f), 1e-6);  // sin roll_j
  EXPECT_NEAR(f[10], 0.1f, 1e-6);            // v_i
  EXPECT_NEAR(f[13], std::sin(0.3f), 1e-6);  // sin roll_i
  EXPECT_NEAR(f[17], 0.5f, 1e-6);            // dx, dy, dz
  EXPECT_NEAR(f[19], 0.3f, 1e-6);
  const float* o = g.feature.data() + 20;
  EXPECT_EQ(o[1], 1.0f);
  EXPECT_NEAR(o[3], 0.2f, 1e-6);
  EXPECT_NEAR(o[4], -0.2f, 1e-6);
  EXPECT_EQ(o[5], 0.0f);
  EXPECT_NEAR(o[6], 0.1f, 1e-6);  // ns_i starts at 6
  for (int k = 13; k < 20; ++k) EXPECT_EQ(o[k], 0.0f);
  // the obstacle cylinder hits agent 2 high above it; agents 0 and 2 do not collide
  uint8_t danger[3], goal[3];
  Episode near = DroneEnv::make_episode(
      at_rest({1.0f, 3.0f, 1.1f}, {1.0f, 3.0f, 1.0f}, {0.0f, 1.0f, 1.9f}), {3.1f}, {3.0f}, 4, 1.5f);
  env.check(near, danger, goal, s);
  EXPECT_EQ(danger[0], 0);
  EXPECT_EQ(danger[1], 1);  // the cylinder at (3.1, 3.0)
  EXPECT_EQ(danger[2], 0);  // 0.1 away in xy from agent 0 but 1.9 above it
}

TEST(Drone, EvaluationScenesStartAtRestAndTrainingScenesMoving) {
  DroneEnv env;
  auto ev = setting_params(env.spec(), "mixed", 32, -1);
  auto tr = setting_params(env.spec(), "train", 3, -1);
  ASSERT_TRUE(ev.ok() && tr.ok());
  auto e = env.make_scene(*ev, 5);
  auto t = env.make_scene(*tr, 5);
  ASSERT_TRUE(e.ok() && t.ok());
  for (int i = 0; i < 32; ++i) {
    for (int v = DroneEnv::kVx; v <= DroneEnv::kYaw; ++v) EXPECT_EQ(e->var(v)[i], 0.0f);
    EXPECT_GE(e->var(DroneEnv::kZ)[i], 0.0f);
    EXPECT_LT(e->var(DroneEnv::kZ)[i], 2.0f);
    EXPECT_GE(e->goal_dim(2)[i], 0.0f);
    EXPECT_LT(e->goal_dim(2)[i], 2.0f);
  }
  float moving = 0;
  for (int v = DroneEnv::kVx; v <= DroneEnv::kYaw; ++v)
    for (int i = 0; i < 3; ++i) moving += std::abs(t->var(v)[i]);
  EXPECT_GT(moving, 0.5f);
  EXPECT_EQ(e->pos_dim, 3);
}

TEST(Drone, ChaseScenesStartMovingAndLevelAmongTheReferencesObstacles) {
  DroneEnv env;
  auto p = setting_params(env.spec(), "chase", 64, -1);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->size, 16);  // max(3, floor(2 sqrt 64))
  double obstacles = 0;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    auto ep = env.make_scene(*p, seed);
    ASSERT_TRUE(ep.ok());
    obstacles += ep->n_obstacles / 30.0;
    float speed = 0;
    for (int i = 0; i < 64; ++i) {
      for (int v = DroneEnv::kVx; v <= DroneEnv::kVz; ++v) {
        EXPECT_LE(std::abs(ep->var(v)[i]), 1.0f);
        speed += std::abs(ep->var(v)[i]);
      }
      for (int v = DroneEnv::kRoll; v <= DroneEnv::kYaw; ++v) EXPECT_EQ(ep->var(v)[i], 0.0f);
      EXPECT_GE(ep->var(DroneEnv::kZ)[i], 0.0f);
      EXPECT_LT(ep->var(DroneEnv::kZ)[i], 2.0f);
    }
    EXPECT_GT(speed / (3 * 64), 0.3f);  // U(-1, 1): a mean magnitude of 0.5
  }
  EXPECT_NEAR(obstacles, 210, 30);  // about 210 on the 16 x 16 map
}

}  // namespace camx
