#include "envs/planar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/rng.h"
#include "envs/car.h"

namespace camx {

namespace {

// a random car episode of n agents and m obstacles on a side x side map
Episode random_episode(int n, int m, float side, uint64_t seed) {
  Stream rng(seed, 0, 0, 0, StreamPurpose::kScene);
  std::vector<float> x(n), y(n), th(n), ox(m), oy(m);
  for (int i = 0; i < n; ++i) {
    x[i] = rng.uniform(0, side);
    y[i] = rng.uniform(0, side);
    th[i] = rng.uniform(-3, 3);
  }
  for (int j = 0; j < m; ++j) {
    ox[j] = rng.uniform(0, side);
    oy[j] = rng.uniform(0, side);
  }
  Episode ep = CarEnv::make_episode(x, y, th, ox, oy, side, 1.5f);
  for (int i = 0; i < n; ++i) {
    ep.goal[i] = rng.uniform(0, side);
    ep.goal[n + i] = rng.uniform(0, side);
  }
  return ep;
}

float dist(float ax, float ay, float bx, float by) { return std::hypot(ax - bx, ay - by); }

}  // namespace

TEST(Planar, GraphsHoldExactlyTheNeighboursWithinTheRadiusSortedByTypeThenSender) {
  const CarEnv car;
  const EnvSpec& spec = car.spec();
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Episode ep = random_episode(40, 30, 6.0f, seed);
    const float* x = ep.var(0);
    const float* y = ep.var(1);
    SwarmGraph g;
    EnvScratch s;
    build_planar_topology(spec, ep, x, y, nullptr, g, s);
    ASSERT_EQ(g.n_agents, 40);
    EXPECT_FALSE(g.features);
    // the features: the writer of the edge's type, given the receiver's state and the sender's
    // state or position
    std::vector<float> feature(static_cast<size_t>(g.n_edges) * spec.edge_dim, 0.0f);
    int calls = 0, i = 0, e = 0;
    write_planar_features(spec, ep, g, feature.data(),
                          [&](EdgeType type, const float* r, const float* t, float* f) {
                            while (g.offset[i + 1] <= e) ++i;
                            const int j = g.source[e];
                            ASSERT_EQ(f, feature.data() + static_cast<size_t>(e) * spec.edge_dim);
                            EXPECT_EQ(type, g.type[e]);
                            EXPECT_EQ(r[0], x[i]);
                            EXPECT_EQ(r[2], ep.var(2)[i]);
                            EXPECT_EQ(t[1], type == kAgentEdge ? y[j] : ep.obstacle_y()[j]);
                            f[type == kAgentEdge ? 0 : 1] = 1, ++calls, ++e;
                          });
    EXPECT_EQ(calls, g.n_edges);
    for (int i = 0; i < 40; ++i) {
      std::vector<int> agents, obstacles;
      for (int j = 0; j < 40; ++j)
        if (j != i && dist(x[i], y[i], x[j], y[j]) < spec.radius) agents.push_back(j);
      for (int j = 0; j < ep.n_obstacles; ++j)
        if (dist(x[i], y[i], ep.obstacle_x()[j], ep.obstacle_y()[j]) < spec.radius)
          obstacles.push_back(j);
      std::vector<int> got_a, got_o;
      for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
        (g.type[e] == kAgentEdge ? got_a : got_o).push_back(g.source[e]);
        // the writer of its type filled its features
        EXPECT_EQ(
            feature[static_cast<size_t>(e) * spec.edge_dim + (g.type[e] == kAgentEdge ? 0 : 1)],
            1.0f);
        if (e > g.offset[i]) {
          EXPECT_LE(g.type[e - 1], g.type[e]);
        }
      }
      EXPECT_EQ(got_a, agents) << "agent " << i;
      EXPECT_EQ(got_o, obstacles) << "agent " << i;
    }
  }
}

TEST(Planar, DangerGoalAndPenetrationAgreeWithDistancesComputedDirectly) {
  const CarEnv car;
  const EnvSpec& spec = car.spec();
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Episode ep = random_episode(60, 40, 4.0f, 10 + seed);
    const float* x = ep.var(0);
    const float* y = ep.var(1);
    std::vector<uint8_t> danger(60), at_goal(60);
    std::vector<float> depth(60);
    EnvScratch s;
    check_planar(spec, ep, x, y, nullptr, danger.data(), at_goal.data(), s);
    penetration_planar(spec, ep, x, y, nullptr, depth.data(), s);
    int in_danger = 0;
    for (int i = 0; i < 60; ++i) {
      float sum = 0;
      bool hit = false;
      for (int j = 0; j < 60; ++j) {
        const float d = dist(x[i], y[i], x[j], y[j]);
        if (j != i && d < spec.danger_dist) hit = true, sum += spec.danger_dist - d;
      }
      for (int j = 0; j < ep.n_obstacles; ++j) {
        const float d = dist(x[i], y[i], ep.obstacle_x()[j], ep.obstacle_y()[j]);
        if (d < spec.danger_dist) hit = true, sum += spec.danger_dist - d;
      }
      EXPECT_EQ(danger[i], hit ? 1 : 0) << i;
      EXPECT_NEAR(depth[i], sum, 1e-5) << i;
      EXPECT_EQ(at_goal[i], dist(x[i], y[i], ep.goal[i], ep.goal[60 + i]) < spec.goal_dist ? 1 : 0);
      in_danger += hit;
    }
    EXPECT_GT(in_danger, 0);  // the map is dense enough for the check to mean something
  }
}

}  // namespace camx
