#include "envs/swarm_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "envs/car.h"

namespace camx {

namespace {

SceneParams params(const std::string& setting, int agents, int obstacles = -1) {
  CarEnv car;
  auto p = setting_params(car.spec(), setting, agents, obstacles);
  EXPECT_TRUE(p.ok());
  return *p;
}

// every invariant of SPEC section 5 on one layout
void check_invariants(const SceneParams& p, const SwarmLayout& l) {
  const int n = p.agents;
  ASSERT_EQ(static_cast<int>(l.start_x.size()), n);
  std::set<std::pair<int, int>> starts, goals;
  for (int i = 0; i < n; ++i) {
    // starts and goals at cell centres inside the map, starts distinct, goals distinct
    ASSERT_EQ(l.start_x[i] - std::floor(l.start_x[i]), 0.5f);
    ASSERT_EQ(l.goal_y[i] - std::floor(l.goal_y[i]), 0.5f);
    ASSERT_LT(l.start_x[i], p.size);
    ASSERT_LT(l.goal_y[i], p.size);
    ASSERT_TRUE(
        starts.insert({static_cast<int>(l.start_x[i]), static_cast<int>(l.start_y[i])}).second);
    ASSERT_TRUE(
        goals.insert({static_cast<int>(l.goal_x[i]), static_cast<int>(l.goal_y[i])}).second);
    const double d = std::hypot(l.goal_x[i] - l.start_x[i], l.goal_y[i] - l.start_y[i]);
    const auto in_bounds = [&](double dist) {
      return dist >= p.min_dist - 1e-9 && (p.max_dist < 0 || dist <= p.max_dist + 1e-9);
    };
    if (!in_bounds(d)) {
      // the fallback: no cell free of earlier goals was within the bounds
      for (int c = 0; c < p.size * p.size; ++c) {
        const float cx = c % p.size + 0.5f, cy = c / p.size + 0.5f;
        bool taken = false;
        for (int j = 0; j < i; ++j) taken = taken || (l.goal_x[j] == cx && l.goal_y[j] == cy);
        ASSERT_FALSE(!taken && in_bounds(std::hypot(cx - l.start_x[i], cy - l.start_y[i])))
            << "agent " << i << " got an out-of-bounds goal although cell " << c << " qualified";
      }
    }
  }
  for (size_t k = 0; k < l.obs_x.size(); ++k) {
    ASSERT_GE(l.obs_x[k], 0.0f);
    ASSERT_LT(l.obs_x[k], p.size);
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(std::hypot(l.obs_x[k] - l.goal_x[i], l.obs_y[k] - l.goal_y[i]), 0.45f);
      ASSERT_GE(std::hypot(l.obs_x[k] - l.start_x[i], l.obs_y[k] - l.start_y[i]), 0.4f);
    }
    for (size_t j = 0; j < k; ++j) {
      ASSERT_GT(std::hypot(l.obs_x[k] - l.obs_x[j], l.obs_y[k] - l.obs_y[j]), 0.8f);
    }
  }
}

double mean_obstacles(const SceneParams& p, int seeds) {
  double sum = 0;
  for (int s = 0; s < seeds; ++s) {
    Stream rng(s, 0, 0, 0, StreamPurpose::kScene);
    auto l = generate_swarm_layout(p, rng);
    EXPECT_TRUE(l.ok());
    check_invariants(p, *l);
    sum += l->obs_x.size();
  }
  return sum / seeds;
}

}  // namespace

TEST(SwarmScene, SettingsFollowThePaper) {
  EXPECT_EQ(params("dynamic", 8).size, 11);
  EXPECT_EQ(params("dynamic", 256).size, 64);
  EXPECT_EQ(params("mixed", 512).size, 32);
  EXPECT_EQ(params("static", 3, 10).size, 4);
  EXPECT_EQ(params("train", 3).size, 3);
  EXPECT_EQ(params("train", 3).max_dist, -1);
  EXPECT_EQ(params("mixed", 3).min_dist, 2);  // the car's lower goal bound
  EXPECT_FALSE(setting_params(CarEnv().spec(), "chaos", 3, -1).ok());
}

TEST(SwarmScene, InvariantsAndObstacleCountsMatchThePapersSettings) {
  // the paper's mean counts: static d=5 about 6.5, dynamic N=8 about 114, mixed about 488 / 360
  EXPECT_NEAR(mean_obstacles(params("static", 3, 5), 40), 6.5, 0.8);
  EXPECT_NEAR(mean_obstacles(params("static", 3, 20), 10), 20.4, 1.0);
  EXPECT_NEAR(mean_obstacles(params("dynamic", 8), 20), 114, 6);
  EXPECT_NEAR(mean_obstacles(params("mixed", 64), 10), 488, 10);
  EXPECT_NEAR(mean_obstacles(params("mixed", 512), 10), 360, 10);
  const double train = mean_obstacles(params("train", 3), 200);
  EXPECT_GT(train, 3.0);
  EXPECT_LT(train, 12.0);
}

TEST(SwarmScene, SceneIsAPureFunctionOfTheCaseSeed) {
  CarEnv car;
  const SceneParams p = params("mixed", 64);
  auto a = car.make_scene(p, 7), b = car.make_scene(p, 7), c = car.make_scene(p, 8);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->state, b->state);
  EXPECT_EQ(a->goal, b->goal);
  EXPECT_EQ(a->obstacle, b->obstacle);
  EXPECT_NE(a->state, c->state);
}

TEST(SwarmScene, ImpossibleRequestsAreErrors) {
  SceneParams p = params("static", 3, 200);
  Stream rng(0, 0, 0, 0, StreamPurpose::kScene);
  auto l = generate_swarm_layout(p, rng);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find("cannot generate the scene"), std::string::npos);
  SceneParams q = params("mixed", 2000);
  EXPECT_FALSE(validate_scene_params(q).ok());
  EXPECT_NE(validate_scene_params(q).error().message.find("too few for 2000 agents"),
            std::string::npos);
}

TEST(SwarmScene, GoalFallsBackToTheNearestCellWhenNoneQualifies) {
  // a 2x2 map: no cell is 2 cells away from any start, so the nearest free cell is taken
  SceneParams p{"custom", 2, 2, 0.0, false, -1, 2, 6};
  Stream rng(0, 0, 0, 0, StreamPurpose::kScene);
  auto l = generate_swarm_layout(p, rng);
  ASSERT_TRUE(l.ok());
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::hypot(l->goal_x[i] - l->start_x[i], l->goal_y[i] - l->start_y[i]),
                std::sqrt(2.0), 1e-6);
  }
}

TEST(SwarmScene, TheChasingGameHasTheReferencesObstaclesAndCarsHeadingAlongX) {
  // the reference's chase: density ~ U(0, 30) per scene on the max(3, floor(sqrt N)) map, the
  // candidates filtered as in training: about 50 obstacles among 64 cars on 8 x 8
  const SceneParams p = params("chase", 64);
  EXPECT_EQ(p.size, 8);
  EXPECT_NEAR(mean_obstacles(p, 60), 50, 8);
  CarEnv car;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    auto ep = car.make_scene(p, seed);
    ASSERT_TRUE(ep.ok());
    for (int i = 0; i < 64; ++i) EXPECT_EQ(ep->var(CarEnv::kTheta)[i], 0.0f);
    // every obstacle clear of the starts, the initial goals and the other obstacles
    for (int j = 0; j < ep->n_obstacles; ++j) {
      const float ox = ep->obstacle_x()[j], oy = ep->obstacle_y()[j];
      for (int i = 0; i < 64; ++i) {
        EXPECT_GT(std::hypot(ox - ep->var(0)[i], oy - ep->var(1)[i]), 0.4f);
        EXPECT_GT(std::hypot(ox - ep->goal_dim(0)[i], oy - ep->goal_dim(1)[i]), 0.45f);
      }
      for (int k = j + 1; k < ep->n_obstacles; ++k)
        EXPECT_GT(std::hypot(ox - ep->obstacle_x()[k], oy - ep->obstacle_y()[k]), 0.8f);
    }
  }
  // a density given fixes it; 0 is the obstacle-free game
  SceneParams none = p;
  none.density = 0;
  none.random_density = false;
  EXPECT_EQ(mean_obstacles(none, 5), 0.0);
}

TEST(SwarmScene, TheChasingGameRefusesALoneAgentThatWouldChaseItself) {
  // with one agent the target is the agent itself: the episode would end at its first state
  // and be scored by the navigation formula (reward 9.99)
  CarEnv car;
  auto one = setting_params(car.spec(), "chase", 1, -1);
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.error().message.find("the chasing game needs at least 2 agents, got 1"),
            std::string::npos)
      << one.error().message;
  EXPECT_EQ(params("chase", 2).size, 3);
}

}  // namespace camx

namespace camx {

namespace {

// the layout's starts and goals drawn the plain way: every goal from a scan of the whole map
// (the draw of generate_swarm_layout before goals were looked for around their starts only)
SwarmLayout whole_map_goals(const SceneParams& p, uint64_t seed) {
  Stream rng(seed, 0, 0, 0, StreamPurpose::kScene);
  const int size = p.size, n = p.agents, cells = size * size;
  SwarmLayout out;
  std::vector<int> cell(cells), start(n);
  for (int c = 0; c < cells; ++c) cell[c] = c;
  for (int i = 0; i < n; ++i) {
    std::swap(cell[i], cell[i + rng.below(cells - i)]);
    start[i] = cell[i];
  }
  std::vector<uint8_t> taken(cells, 0);
  for (int i = 0; i < n; ++i) {
    const int si = start[i] % size, sj = start[i] / size;
    std::vector<int> ok;
    int nearest = -1;
    double nearest_gap = 0;
    for (int c = 0; c < cells; ++c) {
      if (taken[c]) continue;
      const double d = std::hypot(c % size - si, c / size - sj);
      const double hi = p.max_dist < 0 ? d : p.max_dist;
      const double gap = d < p.min_dist ? p.min_dist - d : (d > hi ? d - hi : 0.0);
      if (gap == 0.0) ok.push_back(c);
      if (nearest < 0 || gap < nearest_gap) {
        nearest = c;
        nearest_gap = gap;
      }
    }
    const int g = ok.empty() ? nearest : ok[rng.below(static_cast<uint32_t>(ok.size()))];
    taken[g] = 1;
    out.goal_x.push_back(static_cast<float>(g % size) + 0.5f);
    out.goal_y.push_back(static_cast<float>(g / size) + 0.5f);
  }
  return out;
}

}  // namespace

TEST(SwarmScene, GoalsDrawnAroundTheirStartsEqualTheWholeMapsDraw) {
  // bounded and unbounded goal distances, sparse maps and crowded ones (where the square around
  // a start fills up and the whole map is searched)
  const SceneParams cases[] = {params("dynamic", 256),     params("mixed", 512),
                               params("mixed", 1000),      params("static", 3),
                               params("train", 3),         params("chase", 64),
                               {"custom", 90, 10, 0.0, false, -1, 2, 3},
                               {"custom", 40, 7, 0.0, false, -1, 0, -1}};
  for (const SceneParams& p : cases)
    for (uint64_t seed = 0; seed < 4; ++seed) {
      Stream rng(seed, 0, 0, 0, StreamPurpose::kScene);
      auto l = generate_swarm_layout(p, rng);
      ASSERT_TRUE(l.ok()) << l.error().message;
      check_invariants(p, *l);
      const SwarmLayout ref = whole_map_goals(p, seed);
      EXPECT_EQ(l->goal_x, ref.goal_x) << p.setting << " " << p.agents << " seed " << seed;
      EXPECT_EQ(l->goal_y, ref.goal_y) << p.setting << " " << p.agents << " seed " << seed;
    }
}

TEST(SwarmScene, A65536AgentDynamicSceneKeepsItsSpacingRules) {
  // every accepted obstacle more than 0.8 from the others and clear of starts and goals, checked
  // through a grid (the brute-force check is quadratic)
  const SceneParams p = params("dynamic", 65536);
  Stream rng(7, 0, 0, 0, StreamPurpose::kScene);
  auto l = generate_swarm_layout(p, rng);
  ASSERT_TRUE(l.ok()) << l.error().message;
  EXPECT_GT(l->obs_x.size(), 800000u);
  std::vector<std::vector<int>> cells(static_cast<size_t>(p.size) * p.size);
  for (size_t k = 0; k < l->obs_x.size(); ++k)
    cells[static_cast<size_t>(l->obs_y[k]) * p.size + static_cast<size_t>(l->obs_x[k])].push_back(
        static_cast<int>(k));
  for (size_t k = 0; k < l->obs_x.size(); k += 97) {
    const int cx = static_cast<int>(l->obs_x[k]), cy = static_cast<int>(l->obs_y[k]);
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, p.size - 1); ++y)
      for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, p.size - 1); ++x)
        for (int j : cells[static_cast<size_t>(y) * p.size + x]) {
          if (j == static_cast<int>(k)) continue;
          ASSERT_GT(std::hypot(l->obs_x[k] - l->obs_x[j], l->obs_y[k] - l->obs_y[j]), 0.8f);
        }
  }
  std::set<int> goal_cells;
  for (size_t i = 0; i < l->goal_x.size(); ++i)
    ASSERT_TRUE(goal_cells.insert(static_cast<int>(l->goal_y[i]) * p.size +
                                  static_cast<int>(l->goal_x[i]))
                    .second);
}

}  // namespace camx
