#include "envs/car.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/fastmath.h"
#include "envs/swarm_scene.h"

namespace camx {

CarEnv::CarEnv() {
  spec_.name = "car";
  spec_.state_dim = 3;
  spec_.pos_dim = 2;
  spec_.action_dim = 1;
  spec_.edge_dim = 9;
  spec_.min_goal_dist = 2;
  spec_.state_names = {"x", "y", "theta"};
  spec_.action_names = {"turn"};
}

Episode CarEnv::make_episode(const std::vector<float>& x, const std::vector<float>& y,
                             const std::vector<float>& theta, const std::vector<float>& ox,
                             const std::vector<float>& oy, float map_size, float radius) {
  Episode ep;
  ep.n_agents = static_cast<int>(x.size());
  ep.n_obstacles = static_cast<int>(ox.size());
  ep.state_dim = 3;
  ep.pos_dim = 2;
  ep.map_size = map_size;
  ep.state.insert(ep.state.end(), x.begin(), x.end());
  ep.state.insert(ep.state.end(), y.begin(), y.end());
  ep.state.insert(ep.state.end(), theta.begin(), theta.end());
  ep.goal.insert(ep.goal.end(), x.begin(), x.end());
  ep.goal.insert(ep.goal.end(), y.begin(), y.end());
  ep.obstacle.insert(ep.obstacle.end(), ox.begin(), ox.end());
  ep.obstacle.insert(ep.obstacle.end(), oy.begin(), oy.end());
  ep.obstacle_grid.build(ep.obstacle_x(), ep.obstacle_y(), ep.n_obstacles, radius);
  return ep;
}

Result<Episode> CarEnv::make_scene(const SceneParams& params, uint64_t case_seed) const {
  if (auto st = validate_scene_params(params); !st) return st.error();
  Stream rng(case_seed, 0, 0, 0, StreamPurpose::kScene);
  auto layout = generate_swarm_layout(params, rng);
  if (!layout) return layout.error();
  // headings uniform in [-pi, pi)
  std::vector<float> theta(params.agents);
  for (float& t : theta) t = rng.uniform(-std::numbers::pi_v<float>, std::numbers::pi_v<float>);
  Episode ep = make_episode(layout->start_x, layout->start_y, theta, layout->obs_x,
                            layout->obs_y, static_cast<float>(params.size), spec_.radius);
  std::copy(layout->goal_x.begin(), layout->goal_x.end(), ep.goal.begin());
  std::copy(layout->goal_y.begin(), layout->goal_y.end(), ep.goal.begin() + ep.n_agents);
  return ep;
}

void CarEnv::build_graph(const Episode& ep, SwarmGraph& g, EnvScratch& s) const {
  const int N = ep.n_agents, E = spec_.edge_dim;
  const float* x = ep.var(kX);
  const float* y = ep.var(kY);
  const float* th = ep.var(kTheta);
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  const float r2 = spec_.radius * spec_.radius;
  s.agent_grid.build(x, y, N, spec_.radius);
  g.n_agents = N;
  g.edge_dim = E;
  g.offset.assign(N + 1, 0);
  g.source.clear();
  g.type.clear();
  g.feature.clear();
  for (int i = 0; i < N; ++i) {
    const float si = std::sin(th[i]), ci = std::cos(th[i]);
    // agent -> agent edges, senders ascending
    s.neighbours.clear();
    s.agent_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = x[j] - x[i], dy = y[j] - y[i];
      if (j != i && dx * dx + dy * dy < r2) s.neighbours.push_back(j);
    });
    std::sort(s.neighbours.begin(), s.neighbours.end());
    for (int j : s.neighbours) {
      g.source.push_back(j);
      g.type.push_back(kAgentEdge);
      g.feature.insert(g.feature.end(), {1.0f, 0.0f, 0.0f, std::sin(th[j]), std::cos(th[j]), si,
                                         ci, x[j] - x[i], y[j] - y[i]});
    }
    // obstacle -> agent edges, senders ascending
    s.neighbours.clear();
    ep.obstacle_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = ox[j] - x[i], dy = oy[j] - y[i];
      if (dx * dx + dy * dy < r2) s.neighbours.push_back(j);
    });
    std::sort(s.neighbours.begin(), s.neighbours.end());
    for (int j : s.neighbours) {
      g.source.push_back(j);
      g.type.push_back(kObstacleEdge);
      g.feature.insert(g.feature.end(),
                       {0.0f, 1.0f, 0.0f, si, ci, ox[j] - x[i], oy[j] - y[i], 0.0f, 0.0f});
    }
    g.offset[i + 1] = static_cast<int>(g.source.size());
  }
  g.n_edges = g.offset[N];
}

void CarEnv::preference(const Episode& ep, int i, const float* a, int n, float* cost) const {
  const float x = ep.var(kX)[i], y = ep.var(kY)[i], th = ep.var(kTheta)[i];
  const float gx = ep.goal_dim(0)[i], gy = ep.goal_dim(1)[i];
  for (int j = 0; j < n; ++j) {
    // clamp by value (std::clamp returns a reference, which keeps the loop scalar)
    const float aj = a[j] < -1.0f ? -1.0f : (a[j] > 1.0f ? 1.0f : a[j]);
    const float t = th + kTurnRate * aj;
    float st, ct;
    sincos_fast(t, st, ct);
    const float dx = x + kSpeed * ct - gx, dy = y + kSpeed * st - gy;
    cost[j] = dx * dx + dy * dy;
  }
}

void CarEnv::next_positions(const Episode& ep, int i, const float* a, int n, float* pos) const {
  const float x = ep.var(kX)[i], y = ep.var(kY)[i], th = ep.var(kTheta)[i];
  for (int j = 0; j < n; ++j) {
    const float t = th + kTurnRate * std::clamp(a[j], -1.0f, 1.0f);
    pos[2 * j] = x + kSpeed * std::cos(t);
    pos[2 * j + 1] = y + kSpeed * std::sin(t);
  }
}

void CarEnv::step(Episode& ep, const float* a) const {
  float* x = ep.var(kX);
  float* y = ep.var(kY);
  float* th = ep.var(kTheta);
  for (int i = 0; i < ep.n_agents; ++i) {
    // headings stay in [-pi, pi): only their sine and cosine matter, and small angles keep
    // full float precision however long the episode
    th[i] = std::remainder(th[i] + kTurnRate * std::clamp(a[i], -1.0f, 1.0f), 2.0f * std::numbers::pi_v<float>);
    x[i] += kSpeed * std::cos(th[i]);
    y[i] += kSpeed * std::sin(th[i]);
  }
}

void CarEnv::check(const Episode& ep, uint8_t* danger, uint8_t* at_goal, EnvScratch& s) const {
  const int N = ep.n_agents;
  const float* x = ep.var(kX);
  const float* y = ep.var(kY);
  const float* ox = ep.obstacle_x();
  const float* oy = ep.obstacle_y();
  const float d2 = spec_.danger_dist * spec_.danger_dist;
  const float g2 = spec_.goal_dist * spec_.goal_dist;
  s.agent_grid.build(x, y, N, spec_.radius);
  for (int i = 0; i < N; ++i) {
    bool hit = false;
    s.agent_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = x[j] - x[i], dy = y[j] - y[i];
      hit = hit || (j != i && dx * dx + dy * dy < d2);
    });
    ep.obstacle_grid.for_each_near(x[i], y[i], [&](int j) {
      const float dx = ox[j] - x[i], dy = oy[j] - y[i];
      hit = hit || dx * dx + dy * dy < d2;
    });
    danger[i] = hit ? 1 : 0;
    const float gx = x[i] - ep.goal_dim(0)[i], gy = y[i] - ep.goal_dim(1)[i];
    at_goal[i] = gx * gx + gy * gy < g2 ? 1 : 0;
  }
}

}  // namespace camx
