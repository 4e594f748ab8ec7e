#include "envs/swarm_scene.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <numeric>

namespace camx {

namespace {

constexpr float kGoalClearance = 0.45f;   // obstacle candidates this close to a goal are dropped
constexpr float kStartClearance = 0.4f;   // ... or this close to a start
constexpr float kObstacleSpacing = 0.8f;  // accepted obstacles are farther apart than this
constexpr int kMaxStaticRounds = 20;      // 1, 2, 4, ... candidates, about 1e6 in all

// greedy obstacle acceptance against the obstacles accepted so far, in a flat grid of 0.8-cell
// buckets that hold their obstacles' coordinates inline (a scene of 65536 agents offers ten
// million candidates, each looking at nine buckets: no pointer to follow, few cache lines)
class ObstacleSet {
 public:
  ObstacleSet(int size, const SwarmLayout& layout) : size_(size) {
    n_ = static_cast<int>(std::ceil(size / kObstacleSpacing)) + 1;
    buckets_.assign(static_cast<size_t>(n_) * n_, Bucket{});
    flags_.assign(static_cast<size_t>(size) * size, 0);
    for (size_t i = 0; i < layout.goal_x.size(); ++i)
      flags_[cell(layout.goal_x[i], layout.goal_y[i])] |= 1;
    for (size_t i = 0; i < layout.start_x.size(); ++i)
      flags_[cell(layout.start_x[i], layout.start_y[i])] |= 2;
  }

  // one candidate point => accepted or not
  bool offer(float x, float y, SwarmLayout& out) {
    // starts and goals are cell centres and both clearances are below half a cell, so only the
    // candidate's own cell can hold a start or goal that is too close
    const int c = cell(x, y);
    const float cx = std::floor(x) + 0.5f, cy = std::floor(y) + 0.5f;
    const float d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
    if ((flags_[c] & 1) && d2 < kGoalClearance * kGoalClearance) return false;
    if ((flags_[c] & 2) && d2 < kStartClearance * kStartClearance) return false;
    const int bx = static_cast<int>(x / kObstacleSpacing),
              by = static_cast<int>(y / kObstacleSpacing);
    for (int gy = std::max(by - 1, 0); gy <= std::min(by + 1, n_ - 1); ++gy) {
      for (int gx = std::max(bx - 1, 0); gx <= std::min(bx + 1, n_ - 1); ++gx) {
        const Bucket& b = buckets_[static_cast<size_t>(gy) * n_ + gx];
        for (int k = 0; k < b.count; ++k) {
          const float dx = b.x[k] - x, dy = b.y[k] - y;
          if (dx * dx + dy * dy <= kObstacleSpacing * kObstacleSpacing) return false;
        }
      }
    }
    Bucket& own = buckets_[static_cast<size_t>(by) * n_ + bx];
    // points of one 0.8-cell bucket more than 0.8 apart: at most 3 fit (an equilateral triangle
    // of side 1.035 x 0.8 is the largest in the square; 4 need a side over 0.8); one slot spare
    assert(own.count < Bucket::kCapacity);
    if (own.count == Bucket::kCapacity) return false;  // (unreachable; never written past)
    own.x[own.count] = x;
    own.y[own.count] = y;
    ++own.count;
    out.obs_x.push_back(x);
    out.obs_y.push_back(y);
    return true;
  }

  // the bytes of the grid a map of this side needs (the memory estimate's)
  static uint64_t bytes(uint64_t side) {
    const uint64_t n =
        static_cast<uint64_t>(std::ceil(static_cast<double>(side) / kObstacleSpacing)) + 1;
    return n * n * sizeof(Bucket) + side * side;
  }

 private:
  struct Bucket {
    static constexpr int kCapacity = 4;
    float x[kCapacity] = {}, y[kCapacity] = {};
    int count = 0;
  };
  int cell(float x, float y) const {
    const int i = std::clamp(static_cast<int>(x), 0, size_ - 1);
    const int j = std::clamp(static_cast<int>(y), 0, size_ - 1);
    return j * size_ + i;
  }
  int size_, n_;
  std::vector<Bucket> buckets_;
  std::vector<uint8_t> flags_;  // (size x size) bit 0: goal cell, bit 1: start cell
};

}  // namespace

Result<SceneParams> setting_params(const EnvSpec& spec, const std::string& setting, int agents,
                                   int obstacles) {
  SceneParams p;
  p.setting = setting;
  p.min_dist = spec.min_goal_dist;
  p.max_dist = 6;
  if (setting == "train") {
    p.agents = agents > 0 ? agents : 3;
    p.size = 3;
    p.density = 30.0;
    p.random_density = true;
    p.max_dist = -1;
  } else if (setting == "static") {
    p.agents = agents > 0 ? agents : 3;
    p.size = 4;
    p.min_obstacles = obstacles >= 0 ? obstacles : 10;
  } else if (setting == "dynamic") {
    p.agents = agents;
    p.size = agents > 0 ? static_cast<int>(std::floor(std::sqrt(16.0 * agents))) : 0;
    p.density = 10.0;
  } else if (setting == "mixed") {
    p.agents = agents;
    p.size = 32;
    p.density = 1.0;
  } else if (setting == "chase") {
    // the chasing game as the reference plays it: side max(3, floor(sqrt N)) (car) or
    // max(3, floor(2 sqrt N)) (3-D worlds), obstacles at a density ~ U(0, 30) per scene placed
    // as in training (a given density fixes it; 0: none)
    if (agents == 1)
      return Error{
          "the chasing game needs at least 2 agents, got 1: agent i chases agent "
          "(i - 1) mod N, so a lone agent would chase itself"};
    p.agents = agents;
    const double k = spec.pos_dim == 3 ? 2.0 : 1.0;
    p.size =
        agents > 0
            ? std::max(3, static_cast<int>(std::floor(k * std::sqrt(static_cast<double>(agents)))))
            : 0;
    p.density = 30.0;
    p.random_density = true;
  } else {
    return Error{"unknown setting '" + setting +
                 "' (expected train, static, dynamic, mixed or chase)"};
  }
  return p;
}

RunDefaults SwarmEnv::defaults(const std::string& setting) const {
  RunDefaults d;
  d.agents = setting == "static" || setting == "train" ? 3 : 64;
  d.max_steps = setting == "chase" ? 256 : 512;
  d.obstacle_count = setting == "static";
  return d;
}

bool SwarmEnv::goal_edge(const Episode& ep, int i, float* out) const {
  const EnvSpec& s = spec();
  float state[16], goal[3];
  assert(s.state_dim <= 16 && s.pos_dim <= 3);
  for (int v = 0; v < s.state_dim; ++v) state[v] = ep.var(v)[i];
  for (int d = 0; d < s.pos_dim; ++d) goal[d] = ep.goal_dim(d)[i];
  return edge_features(kGoalEdge, state, goal, out, nullptr, nullptr);
}

void SwarmEnv::swarm_spec(EnvSpec& s) {
  s.measures_penetration = true;
  s.learned_baselines = true;
  s.settings = {"train", "static", "dynamic", "mixed", "chase"};
  // the static setting's 3 agents among 10 obstacles, dynamic and mixed small and large, the
  // chasing game with and without obstacles
  s.calibration_points = {{"static", 3, 10, {}},  {"dynamic", 16, -1, {}}, {"dynamic", 128, -1, {}},
                          {"mixed", 64, -1, {}},  {"mixed", 256, -1, {}},  {"chase", 64, -1, {}},
                          {"chase", 64, -1, 0.0}};
}

Result<Episode> SwarmEnv::given_scene(std::vector<float> state, std::vector<float> goal,
                                      std::vector<float> obstacle, float map_size) const {
  const EnvSpec& sp = spec();
  const size_t n = state.size() / sp.state_dim, m = obstacle.size() / 2;
  if (n < 1 || state.size() != n * sp.state_dim || goal.size() != n * sp.pos_dim ||
      obstacle.size() != 2 * m)
    return Error{"a " + sp.name + " scene has state (N x " + std::to_string(sp.state_dim) +
                 "), goals (N x " + std::to_string(sp.pos_dim) + ") and obstacles (M x 2)"};
  if (n > static_cast<size_t>(kMaxAgents))
    return Error{"agents must be at most " + std::to_string(kMaxAgents)};
  for (const auto* v : {&state, &goal, &obstacle})
    for (float x : *v)
      if (!std::isfinite(x)) return Error{"a scene's numbers must be finite"};
  const std::vector<float> ox(obstacle.begin(), obstacle.begin() + m),
      oy(obstacle.begin() + m, obstacle.end());
  Episode ep =
      assemble_episode(sp.state_dim, sp.pos_dim, std::move(state), ox, oy, map_size, sp.radius);
  ep.goal = std::move(goal);
  return ep;
}

Episode assemble_episode(int state_dim, int pos_dim, std::vector<float> state,
                         const std::vector<float>& ox, const std::vector<float>& oy, float map_size,
                         float radius) {
  Episode ep;
  ep.state_dim = state_dim;
  ep.pos_dim = pos_dim;
  ep.n_agents = static_cast<int>(state.size()) / state_dim;
  ep.n_obstacles = static_cast<int>(ox.size());
  ep.map_size = map_size;
  ep.state = std::move(state);
  ep.goal.assign(ep.state.begin(),
                 ep.state.begin() + static_cast<ptrdiff_t>(pos_dim) * ep.n_agents);
  ep.obstacle = ox;
  ep.obstacle.insert(ep.obstacle.end(), oy.begin(), oy.end());
  ep.obstacle_grid.build(ep.obstacle_x(), ep.obstacle_y(), ep.n_obstacles, radius);
  return ep;
}

Status validate_scene_params(const SceneParams& p) {
  if (p.agents <= 0)
    return Error{"agents must be a positive integer, got " + std::to_string(p.agents)};
  if (p.size <= 0)
    return Error{"map size must be a positive integer, got " + std::to_string(p.size)};
  if (p.agents > kMaxAgents)
    return Error{"agents must be at most " + std::to_string(kMaxAgents) + ", got " +
                 std::to_string(p.agents)};
  if (p.size > kMaxMapSide)
    return Error{"map size must be at most " + std::to_string(kMaxMapSide) + " cells a side, got " +
                 std::to_string(p.size)};
  if (static_cast<int64_t>(p.size) * p.size < p.agents) {
    return Error{"a " + std::to_string(p.size) + "x" + std::to_string(p.size) + " map has " +
                 std::to_string(p.size * p.size) + " cells, too few for " +
                 std::to_string(p.agents) + " agents (one start cell and one goal cell each)"};
  }
  // drawing unbounded goals visits every cell once per agent (bounded ones a fixed square)
  if (p.max_dist < 0 && static_cast<int64_t>(p.size) * p.size * p.agents > kMaxGoalWork)
    return Error{std::to_string(p.agents) + " agents on a " + std::to_string(p.size) + "x" +
                 std::to_string(p.size) + " map: drawing their goals visits agents x cells = " +
                 std::to_string(static_cast<int64_t>(p.size) * p.size * p.agents) +
                 " cells, more than the " + std::to_string(kMaxGoalWork) +
                 " a scene may (minutes per scene); use a smaller map or fewer agents"};
  if (!(p.density >= 0.0) || p.density > 1000.0) {
    return Error{"obstacle density must be in [0, 1000], got " + std::to_string(p.density)};
  }
  if (p.density * p.size * p.size > kMaxObstacleCandidates)
    return Error{"density " + std::to_string(p.density) + " on a " + std::to_string(p.size) +
                 "-cell side draws " +
                 std::to_string(static_cast<int64_t>(p.density * p.size * p.size)) +
                 " obstacle candidates, more than the " + std::to_string(kMaxObstacleCandidates) +
                 " a scene may draw"};
  if (p.min_dist < 0) return Error{"min goal distance must be >= 0"};
  if (p.max_dist >= 0 && p.max_dist < p.min_dist)
    return Error{"max goal distance is below the min"};
  return Ok{};
}

namespace {

// how far a goal cell is outside a start's bounds [min_dist, max_dist] (0: within)
double goal_gap(const SceneParams& p, int c, int si, int sj) {
  const int size = p.size;
  const double d = std::hypot(c % size - si, c / size - sj);
  const double hi = p.max_dist < 0 ? d : p.max_dist;
  return d < p.min_dist ? p.min_dist - d : (d > hi ? d - hi : 0.0);
}

// The goal cell of the agent starting in cell `start`: uniformly among the free cells within
// its bounds, listed in cell order (`ok`, reused), else the free cell nearest to the bounds
// (lowest cell index on ties). With a bounded max_dist only the square of half-width
// floor(max_dist) around the start can hold such cells, and it is listed in cell order too: the
// same list and the same draw as a scan of the whole map, in time independent of the map.
int draw_goal_cell(const SceneParams& p, int start, const std::vector<uint8_t>& taken,
                   std::vector<int>& ok, Stream& rng) {
  const int size = p.size, si = start % size, sj = start / size;
  ok.clear();
  if (p.max_dist >= 0) {
    const int r = static_cast<int>(std::floor(p.max_dist));
    for (int j = std::max(0, sj - r); j <= std::min(size - 1, sj + r); ++j)
      for (int i = std::max(0, si - r); i <= std::min(size - 1, si + r); ++i) {
        const int c = j * size + i;
        if (!taken[c] && goal_gap(p, c, si, sj) == 0.0) ok.push_back(c);
      }
    if (!ok.empty()) return ok[rng.below(static_cast<uint32_t>(ok.size()))];
  }
  // the whole map: unbounded goal distances, or a bounded square that is full
  int nearest = -1;
  double nearest_gap = 0;
  for (int c = 0; c < size * size; ++c) {
    if (taken[c]) continue;
    const double gap = goal_gap(p, c, si, sj);
    if (gap == 0.0) ok.push_back(c);
    if (nearest < 0 || gap < nearest_gap) {
      nearest = c;
      nearest_gap = gap;
    }
  }
  return ok.empty() ? nearest : ok[rng.below(static_cast<uint32_t>(ok.size()))];
}

}  // namespace

Result<SwarmLayout> generate_swarm_layout(const SceneParams& p, Stream& rng) {
  const int size = p.size, n = p.agents, cells = size * size;
  SwarmLayout out;
  // starts: n distinct cells, uniformly (partial Fisher-Yates)
  std::vector<int> cell(cells);
  std::iota(cell.begin(), cell.end(), 0);
  std::vector<int> start(n);
  for (int i = 0; i < n; ++i) {
    std::swap(cell[i], cell[i + rng.below(cells - i)]);
    start[i] = cell[i];
    out.start_x.push_back(static_cast<float>(start[i] % size) + 0.5f);
    out.start_y.push_back(static_cast<float>(start[i] / size) + 0.5f);
  }
  // goals: agent by agent, a cell no other goal has, its cell distance within the bounds
  // (uniformly), else the free cell nearest to the bounds (lowest cell index on ties)
  std::vector<uint8_t> goal_taken(cells, 0);
  std::vector<int> ok;
  for (int i = 0; i < n; ++i) {
    const int g = draw_goal_cell(p, start[i], goal_taken, ok, rng);
    goal_taken[g] = 1;
    out.goal_x.push_back(static_cast<float>(g % size) + 0.5f);
    out.goal_y.push_back(static_cast<float>(g / size) + 0.5f);
  }
  // obstacles: uniform candidates, filtered, accepted greedily
  ObstacleSet accepted(size, out);
  const float side = static_cast<float>(size);
  auto offer_round = [&](int64_t count) {
    for (int64_t k = 0; k < count; ++k) {
      const float x = rng.uniform() * side, y = rng.uniform() * side;
      accepted.offer(x, y, out);
    }
  };
  if (p.min_obstacles >= 0) {
    for (int round = 0; static_cast<int>(out.obs_x.size()) < p.min_obstacles; ++round) {
      if (round == kMaxStaticRounds) {
        return Error{"cannot generate the scene: only " + std::to_string(out.obs_x.size()) +
                     " obstacles fit on a " + std::to_string(size) + "x" + std::to_string(size) +
                     " map with these starts and goals (asked for at least " +
                     std::to_string(p.min_obstacles) + ")"};
      }
      offer_round(int64_t{1} << round);
    }
  } else {
    const double density = p.random_density ? rng.uniform_double() * p.density : p.density;
    offer_round(static_cast<int64_t>(density * size * size));
  }
  return out;
}

SwarmEnv::SceneMemory SwarmEnv::scene_memory(const SceneParams& p) const {
  const uint64_t side = static_cast<uint64_t>(std::max(p.size, 0)), cells = side * side;
  const uint64_t n = static_cast<uint64_t>(std::max(p.agents, 0));
  const uint64_t buckets = static_cast<uint64_t>(std::ceil(side / kObstacleSpacing)) + 1;
  // accepted obstacles: at most the candidates, and no more than fit 0.8 apart
  const double candidates = p.min_obstacles >= 0 ? double(1 << kMaxStaticRounds)
                                                 : std::max(p.density, 0.0) * double(cells);
  const uint64_t obstacles =
      static_cast<uint64_t>(std::min(candidates, 1.2 * double(buckets * buckets)));
  const uint64_t grid = std::min<uint64_t>(cells, 1u << 22);  // SpatialGrid's cap
  SceneMemory m;
  m.episode = 4 * n * (2 * spec().state_dim + spec().pos_dim) + 16 * obstacles + 8 * grid + 4096;
  // cell (int) and goal_taken (a byte) per cell, the obstacle grid and its cell flags
  m.making = 5 * cells + ObstacleSet::bytes(side) + 8 * obstacles + 16 * n;
  return m;
}

}  // namespace camx
