#include "envs/dubins.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "envs/swarm_scene.h"

namespace camx {

TEST(Dubins, StepTurnsThenAcceleratesThenMovesAndClipsTheSpeed) {
  DubinsEnv env;
  Episode ep = DubinsEnv::make_episode({1.0f, 2.0f}, {1.0f, 2.0f}, {0.5f, 0.99f}, {0.0f, 1.0f}, {},
                                       {}, 4, 1.5f);
  const float a[4] = {1.0f, 0.5f, 1.0f, -2.0f};  // agent 1's turn is clipped to -1
  env.step(ep, a);
  EXPECT_NEAR(ep.var(DubinsEnv::kTheta)[0], 0.1f, 1e-6);
  EXPECT_NEAR(ep.var(DubinsEnv::kV)[0], 0.55f, 1e-6);
  EXPECT_NEAR(ep.var(DubinsEnv::kX)[0], 1.0f + 0.05f * 0.55f * std::cos(0.1f), 1e-6);
  EXPECT_NEAR(ep.var(DubinsEnv::kY)[0], 1.0f + 0.05f * 0.55f * std::sin(0.1f), 1e-6);
  EXPECT_NEAR(ep.var(DubinsEnv::kTheta)[1], 0.8f, 1e-6);
  EXPECT_FLOAT_EQ(ep.var(DubinsEnv::kV)[1], 1.0f);  // 0.99 + 0.05 clipped to 1
  // braking stops at 0
  const float brake[4] = {-1.0f, 0.0f, -1.0f, 0.0f};
  for (int k = 0; k < 30; ++k) env.step(ep, brake);
  EXPECT_EQ(ep.var(DubinsEnv::kV)[0], 0.0f);
}

TEST(Dubins, EdgesCarrySpeedAndHeadingInTheCarsLayout) {
  DubinsEnv env;
  Episode ep = DubinsEnv::make_episode({1.0f, 1.5f}, {1.0f, 1.2f}, {0.3f, 0.7f}, {0.2f, -1.0f},
                                       {1.4f}, {0.6f}, 4, 1.5f);
  SwarmGraph g;
  EnvScratch s;
  env.build_graph(ep, g, s);
  ASSERT_EQ(g.edges_of(0), 2);
  const float* a = g.feature.data();  // agent 1 -> agent 0
  const float want_a[11] = {
      1,    0,   0, 0.7f, std::sin(-1.0f), std::cos(-1.0f), 0.3f, std::sin(0.2f), std::cos(0.2f),
      0.5f, 0.2f};
  for (int k = 0; k < 11; ++k) EXPECT_NEAR(a[k], want_a[k], 1e-6) << k;
  const float* o = g.feature.data() + 11;  // obstacle -> agent 0
  const float want_o[11] = {0, 1, 0, 0.3f, std::sin(0.2f), std::cos(0.2f), 0.4f, -0.4f, 0, 0, 0};
  for (int k = 0; k < 11; ++k) EXPECT_NEAR(o[k], want_o[k], 1e-6) << k;
  EXPECT_EQ(g.type[0], kAgentEdge);
  EXPECT_EQ(g.type[1], kObstacleEdge);
}

TEST(Dubins, PenetrationSumsTheDepthIntoEveryDangerZoneAndIsZeroOutOfDanger) {
  DubinsEnv env;
  // agents 0 and 1 0.1 apart, an obstacle 0.2 from agent 0 (0.3 from agent 1: not in danger
  // range, strict), agent 2 alone
  Episode ep = DubinsEnv::make_episode({1.0f, 1.1f, 3.0f}, {1.0f, 1.0f, 3.0f}, {0, 0, 0}, {0, 0, 0},
                                       {0.8f}, {1.0f}, 4, 1.5f);
  std::vector<float> depth(3, -1.0f);
  std::vector<uint8_t> danger(3), at_goal(3);
  EnvScratch s;
  ASSERT_TRUE(env.penetration(ep, depth.data(), s));
  EXPECT_NEAR(depth[0], (0.3f - 0.1f) + (0.3f - 0.2f), 1e-5);
  EXPECT_NEAR(depth[1], 0.3f - 0.1f, 1e-5);
  EXPECT_EQ(depth[2], 0.0f);
  env.check(ep, danger.data(), at_goal.data(), s);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(danger[i] != 0, depth[i] > 0.0f) << i;
  // moving agent 1 away lowers both agents' depths
  ep.var(DubinsEnv::kX)[1] = 1.2f;
  std::vector<float> after(3);
  env.penetration(ep, after.data(), s);
  EXPECT_LT(after[0], depth[0]);
  EXPECT_LT(after[1], depth[1]);
}

TEST(Dubins, PreferenceIsTheDistanceToTheGoalPlusTheHeadingTerm) {
  DubinsEnv env;
  Episode ep = DubinsEnv::make_episode({1.0f}, {1.0f}, {1.0f}, {0.0f}, {}, {}, 4, 1.5f);
  ep.goal = {3.0f, 1.0f};  // straight ahead
  const float a[6] = {0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 0.0f};
  float cost[3];
  env.preference(ep, 0, a, 3, cost);
  // straight at speed 1: next x = 1.05, heading error 0
  EXPECT_NEAR(cost[0], 1.95f * 1.95f, 1e-4);
  // turning away costs more, and the heading term is 0.1 |0.2 - bearing|
  const float nx = 1.0f + 0.05f * std::cos(0.2f), ny = 1.0f + 0.05f * std::sin(0.2f);
  const float want = (nx - 3) * (nx - 3) + (ny - 1) * (ny - 1) +
                     0.1f * std::abs(0.2f - std::atan2(1 - ny, 3 - nx));
  EXPECT_NEAR(cost[1], want, 1e-5);
  EXPECT_GT(cost[1], cost[0]);
  EXPECT_NEAR(cost[2], 1.95f * 1.95f, 1e-4);  // speed is already at its limit
  float pos[6];
  env.next_positions(ep, 0, a, 3, pos);
  EXPECT_NEAR(pos[2], nx, 1e-6);
  EXPECT_NEAR(pos[3], ny, 1e-6);
}

TEST(Dubins, ScenesStartAtRestInDistinctCellsAndRepeat) {
  DubinsEnv env;
  auto p = setting_params(env.spec(), "mixed", 64, -1);
  ASSERT_TRUE(p.ok());
  auto a = env.make_scene(*p, 3), b = env.make_scene(*p, 3);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->state, b->state);
  for (int i = 0; i < 64; ++i) EXPECT_EQ(a->var(DubinsEnv::kV)[i], 0.0f);
  std::set<std::pair<float, float>> cells;
  for (int i = 0; i < 64; ++i) cells.insert({a->var(0)[i], a->var(1)[i]});
  EXPECT_EQ(cells.size(), 64u);
  EXPECT_EQ(a->state_dim, 4);
}

TEST(Dubins, TrainingScenesStartMovingAtSpeedsBetweenZeroAndOne) {
  DubinsEnv env;
  auto p = setting_params(env.spec(), "train", 3, -1);
  ASSERT_TRUE(p.ok());
  float lo = 1.0f, hi = 0.0f;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    auto ep = env.make_scene(*p, seed);
    ASSERT_TRUE(ep.ok());
    for (int i = 0; i < 3; ++i) {
      lo = std::min(lo, ep->var(DubinsEnv::kV)[i]);
      hi = std::max(hi, ep->var(DubinsEnv::kV)[i]);
    }
  }
  EXPECT_GE(lo, 0.0f);
  EXPECT_LT(lo, 0.1f);
  EXPECT_LE(hi, 1.0f);
  EXPECT_GT(hi, 0.9f);
}

// the estimate is within its bound of preference for every candidate: far from and near the
// goal, on it at rest, on small and large maps
TEST(Dubins, PreferenceEstimateIsWithinItsBoundOfTheExactCost) {
  DubinsEnv env;
  std::mt19937 gen(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int used = 0;
  double widest = 0;
  for (int t = 0; t < 3000; ++t) {
    const float scale = t % 4 == 0 ? 10.0f : (t % 4 == 1 ? 0.5f : (t % 4 == 2 ? 0.03f : 0.0f));
    const float centre = t % 2 == 0 ? 2.0f : 60.0f;
    std::vector<float> x{centre + u(gen)}, y{centre + u(gen)}, v{0.5f + 0.5f * u(gen)},
        th{3.14f * u(gen)};
    if (t % 5 == 0) v[0] = 0.0f;
    Episode ep = DubinsEnv::make_episode(x, y, v, th, {}, {}, 64, 1.5f);
    ep.goal[0] = x[0] + scale * u(gen), ep.goal[1] = y[0] + scale * u(gen);
    const int n = 300;
    std::vector<float> a(2 * n), exact(n), est(n), err(n);
    for (float& z : a) z = 1.2f * u(gen);
    env.preference(ep, 0, a.data(), n, exact.data());
    if (!env.preference_estimate(ep, 0, a.data(), n, est.data(), err.data())) continue;
    ++used;
    for (int j = 0; j < n; ++j) {
      ASSERT_GE(err[j], 0.0f);
      ASSERT_LE(std::abs(est[j] - exact[j]), err[j]) << "trial " << t << " candidate " << j;
      widest = std::max(widest, static_cast<double>(err[j]));
    }
  }
  EXPECT_EQ(used, 3000);
  EXPECT_LT(widest, 0.05) << "bounds narrow enough to leave most candidates estimated";
}

}  // namespace camx
