#include "envs/car.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camx {

TEST(Car, StepTurnsThenMovesAlongTheNewHeading) {
  CarEnv car;
  Episode ep = CarEnv::make_episode({1.0f, 2.0f}, {1.0f, 2.0f}, {0.0f, 1.0f}, {}, {}, 4, 1.5f);
  const float a[] = {0.5f, -3.0f};  // the second is clipped to -1
  car.step(ep, a);
  const float t0 = 0.5f * 2.0943951f, t1 = 1.0f - 2.0943951f;
  EXPECT_FLOAT_EQ(ep.var(CarEnv::kTheta)[0], t0);
  EXPECT_FLOAT_EQ(ep.var(CarEnv::kX)[0], 1.0f + 0.05f * std::cos(t0));
  EXPECT_FLOAT_EQ(ep.var(CarEnv::kY)[0], 1.0f + 0.05f * std::sin(t0));
  EXPECT_FLOAT_EQ(ep.var(CarEnv::kTheta)[1], t1);
  EXPECT_FLOAT_EQ(ep.var(CarEnv::kX)[1], 2.0f + 0.05f * std::cos(t1));
}

TEST(Car, EdgeFeaturesAreNeighbourMinusEgoWithHeadingsAndOneHotType) {
  CarEnv car;
  // agent 0 at (1,1) heading 0.3; agent 1 at (2,1.5) heading -1; agent 2 out of range;
  // obstacle 0 at (1.5, 0.5) in range, obstacle 1 at (2.5, 1) exactly 1.5 away (excluded)
  Episode ep = CarEnv::make_episode({1.0f, 2.0f, 5.0f}, {1.0f, 1.5f, 5.0f}, {0.3f, -1.0f, 0.0f},
                                    {1.5f, 2.5f}, {0.5f, 1.0f}, 6, 1.5f);
  SwarmGraph g;
  EnvScratch s;
  car.build_graph(ep, g, s);
  ASSERT_EQ(g.edges_of(0), 2);
  const float* f = g.feature.data();
  const float want_a[] = {
      1, 0, 0, std::sin(-1.0f), std::cos(-1.0f), std::sin(0.3f), std::cos(0.3f), 1.0f, 0.5f};
  const float want_o[] = {0, 1, 0, std::sin(0.3f), std::cos(0.3f), 0.5f, -0.5f, 0, 0};
  EXPECT_EQ(g.type[0], kAgentEdge);
  EXPECT_EQ(g.source[0], 1);
  EXPECT_EQ(g.type[1], kObstacleEdge);
  EXPECT_EQ(g.source[1], 0);
  for (int c = 0; c < 9; ++c) {
    EXPECT_FLOAT_EQ(f[c], want_a[c]) << c;
    EXPECT_FLOAT_EQ(f[9 + c], want_o[c]) << c;
  }
  // agent 1 sees agent 0 and both obstacles (obstacle 1 is 0.707 away)
  EXPECT_EQ(g.edges_of(1), 3);
  EXPECT_EQ(g.edges_of(2), 0);
}

TEST(Car, GraphMatchesABruteForceNeighbourScanOnALargeSwarm) {
  CarEnv car;
  SceneParams p{"mixed", 512, 32, 1.0, false, -1, 2, 6};
  auto ep = car.make_scene(p, 3);
  ASSERT_TRUE(ep.ok());
  SwarmGraph g;
  EnvScratch s;
  car.build_graph(*ep, g, s);
  const float* x = ep->var(CarEnv::kX);
  const float* y = ep->var(CarEnv::kY);
  for (int i = 0; i < ep->n_agents; ++i) {
    std::vector<int> want_a, want_o;
    for (int j = 0; j < ep->n_agents; ++j) {
      if (j != i && std::hypot(x[j] - x[i], y[j] - y[i]) < 1.5f) want_a.push_back(j);
    }
    for (int j = 0; j < ep->n_obstacles; ++j) {
      if (std::hypot(ep->obstacle_x()[j] - x[i], ep->obstacle_y()[j] - y[i]) < 1.5f)
        want_o.push_back(j);
    }
    std::vector<int> got_a, got_o;
    for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
      (g.type[e] == kAgentEdge ? got_a : got_o).push_back(g.source[e]);
    }
    ASSERT_EQ(got_a, want_a) << "agent " << i;
    ASSERT_EQ(got_o, want_o) << "agent " << i;
  }
}

TEST(Car, DangerAndGoalChecks) {
  CarEnv car;
  // agents 0 and 1 are 0.29 apart (danger), agent 2 is 0.29 from an obstacle, agent 3 is safe
  Episode ep = CarEnv::make_episode({0.0f, 0.29f, 5.0f, 9.0f}, {0.0f, 0.0f, 5.0f, 9.0f},
                                    {0, 0, 0, 0}, {5.29f}, {5.0f}, 10, 1.5f);
  ep.goal = {0.44f, 9.0f, 5.0f, 9.46f, 0.0f, 0.0f, 5.0f, 9.0f};
  uint8_t danger[4], at_goal[4];
  EnvScratch s;
  car.check(ep, danger, at_goal, s);
  EXPECT_EQ(danger[0], 1);
  EXPECT_EQ(danger[1], 1);
  EXPECT_EQ(danger[2], 1);
  EXPECT_EQ(danger[3], 0);
  EXPECT_EQ(at_goal[0], 1);  // 0.44 < 0.45
  EXPECT_EQ(at_goal[1], 0);
  EXPECT_EQ(at_goal[2], 1);
  EXPECT_EQ(at_goal[3], 0);  // 0.46 away
}

TEST(Car, PreferenceIsTheSquaredDistanceOfTheNextPositionToTheGoal) {
  CarEnv car;
  Episode ep = CarEnv::make_episode({1.0f}, {1.0f}, {0.5f}, {}, {}, 4, 1.5f);
  ep.goal = {2.0f, 3.0f};
  const float a[] = {-1.0f, 0.0f, 0.25f};
  float cost[3];
  car.preference(ep, 0, a, 3, cost);
  for (int j = 0; j < 3; ++j) {
    const float t = 0.5f + 2.0943951f * a[j];
    const float dx = 1.0f + 0.05f * std::cos(t) - 2.0f, dy = 1.0f + 0.05f * std::sin(t) - 3.0f;
    EXPECT_NEAR(cost[j], dx * dx + dy * dy, 1e-6f);
  }
}

}  // namespace camx
