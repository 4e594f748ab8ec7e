#include "core/policy/orca.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace camx {

namespace {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// |p x v| (2-D: the determinant's magnitude)
double cross_norm(const Vec<2>& p, const Vec<2>& v) { return std::abs(p.x() * v.y() - p.y() * v.x()); }
double cross_norm(const Vec<3>& p, const Vec<3>& v) { return p.cross(v).norm(); }

// a unit vector along w, or along `otherwise` where w vanishes
template <int D>
Vec<D> unit_or(const Vec<D>& w, const Vec<D>& otherwise) {
  if (w.squaredNorm() > 1e-24) return w.normalized();
  if (otherwise.squaredNorm() > 1e-24) return otherwise.normalized();
  Vec<D> e = Vec<D>::Zero();
  e[0] = 1;
  return e;
}

// a direction perpendicular to p (2-D: p turned left), odd in p: the neighbour's, from -p, is
// the opposite, so two agents on one line pass each other on opposite sides
Vec<2> across(const Vec<2>& p) { return Vec<2>(-p.y(), p.x()); }
Vec<3> across(const Vec<3>& p) { return p.squaredNorm() > 0 ? p.unitOrthogonal() : Vec<3>(0, 0, 1); }

}  // namespace

OrcaParams orca_params(const EnvSpec& spec) {
  OrcaParams p;
  p.radius = spec.danger_dist;
  const double cruise = spec.cruise_speed > 0 ? spec.cruise_speed : 1.0;
  p.horizon_agents = p.horizon_obstacles = spec.radius / (2 * cruise);
  return p;
}

template <int D>
HalfSpace<D> orca_half_space(const Vec<D>& p, const Vec<D>& v_self, const Vec<D>& v_other,
                             double radius, double horizon, double share) {
  const Vec<D> v = v_self - v_other;  // the relative velocity
  const double R = radius, p2 = p.squaredNorm();
  Vec<D> n, u;
  if (p2 > R * R) {
    // the velocity obstacle: the cone of the disc (ball) of radius R about p, truncated at
    // the disc of radius R / horizon about p / horizon
    const Vec<D> w = v - p / horizon;
    const double wp = w.dot(p);
    if (wp < 0 && wp * wp > R * R * w.squaredNorm()) {
      // nearest the truncating circle
      n = unit_or<D>(w, -p);
      u = (R / horizon - w.norm()) * n;
    } else {
      // nearest the cone's side: on the ray of ball centres t p, the one whose ball's surface
      // v is nearest
      const double b = p.dot(v), side = cross_norm(p, v) * R / std::sqrt(p2 - R * R);
      const double t = (b + side) / p2;
      const Vec<D> ww = v - t * p;
      // (v on the cone's axis: both sides are as near; one is taken, the same for both agents)
      n = unit_or<D>(ww, across(p));
      u = (R * t - ww.norm()) * n;
    }
  } else {
    // in contact: leave the disc within one step
    const Vec<D> w = v - p;
    n = unit_or<D>(w, -p);
    u = (R - w.norm()) * n;
  }
  return HalfSpace<D>{v_self + share * u, n};
}

template <int D>
OrcaSolution<D> orca_velocity(const Vec<D>& position, const Vec<D>& velocity,
                              const Vec<D>& preferred, double max_speed,
                              const std::vector<OrcaNeighbour<D>>& neighbours,
                              const OrcaParams& params) {
  std::vector<HalfSpace<D>> c;
  c.reserve(neighbours.size());
  for (const bool obstacles : {true, false})
    for (const OrcaNeighbour<D>& nb : neighbours) {
      if (nb.obstacle != obstacles) continue;
      Vec<D> p = nb.position - position, v = velocity, w = nb.velocity;
      if (nb.vertical && D == 3) p[D - 1] = v[D - 1] = w[D - 1] = 0;
      HalfSpace<D> h = orca_half_space<D>(p, v, w, params.radius,
                                          obstacles ? params.horizon_obstacles
                                                    : params.horizon_agents,
                                          obstacles ? 1.0 : 0.5);
      if (nb.vertical && D == 3) h.point[D - 1] = velocity[D - 1];
      c.push_back(h);
    }
  int hard = 0;
  for (const OrcaNeighbour<D>& nb : neighbours) hard += nb.obstacle;
  return solve_orca<D>(c, hard, max_speed, preferred);
}

template HalfSpace<2> orca_half_space<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&, double,
                                         double, double);
template HalfSpace<3> orca_half_space<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&, double,
                                         double, double);
template OrcaSolution<2> orca_velocity<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&, double,
                                          const std::vector<OrcaNeighbour<2>>&, const OrcaParams&);
template OrcaSolution<3> orca_velocity<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&, double,
                                          const std::vector<OrcaNeighbour<3>>&, const OrcaParams&);

namespace {

// the neighbours of agent i's graph: agents moving at their velocities, obstacles at rest (at
// the agent's height: a vertical cylinder where the obstacles have fewer rows than positions)
template <int D>
std::vector<OrcaNeighbour<D>> graph_neighbours(const ActInput& in, int i, const Vec<D>& position) {
  const Episode& ep = in.ep;
  const SwarmGraph& g = in.graph;
  const int rows = ep.n_obstacles > 0 ? static_cast<int>(ep.obstacle.size()) / ep.n_obstacles : 0;
  std::vector<OrcaNeighbour<D>> nb;
  float v[D];
  for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
    OrcaNeighbour<D> n;
    const int j = g.source[e];
    n.obstacle = g.type[e] != kAgentEdge;
    n.velocity.setZero();
    n.position = position;
    if (n.obstacle) {
      for (int d = 0; d < std::min(D, rows); ++d)
        n.position[d] = ep.obstacle[static_cast<size_t>(d) * ep.n_obstacles + j];
      n.vertical = rows < D;
    } else {
      in.env.velocity(ep, j, v);
      for (int d = 0; d < D; ++d) {
        n.position[d] = ep.var(d)[j];
        n.velocity[d] = v[d];
      }
    }
    nb.push_back(n);
  }
  return nb;
}

// Block agent b's ORCA choice: its candidates' displacements, the preferred one (the lowest
// exact cost), the neighbours of its graph, the program, then the closest displacement.
template <int D>
ActionChoice orca_choice(const ActInput& in, int first, int b, PolicyScratch& s) {
  const Env& env = in.env;
  const Episode& ep = in.ep;
  const int i = first + b, nc = in.config.candidates, A = env.spec().action_dim;
  LazyCosts costs = lazy_costs(env, ep, nc, first, b, s);
  make_min_exact(costs, s);
  const int preferred = static_cast<int>(std::min_element(costs.cost, costs.cost + nc) - costs.cost);
  Vec<D> position, velocity;
  float v[D];
  env.velocity(ep, i, v);
  for (int d = 0; d < D; ++d) {
    position[d] = ep.var(d)[i];
    velocity[d] = v[d];
  }
  s.next_pos.resize(static_cast<size_t>(nc) * D);
  env.next_positions(ep, i, s.cand.data() + static_cast<size_t>(b) * nc * A, nc, s.next_pos.data());
  auto displacement = [&](int j) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = s.next_pos[static_cast<size_t>(j) * D + d] - position[d];
    return x;
  };
  double max_speed = 0;
  for (int j = 0; j < nc; ++j) max_speed = std::max(max_speed, displacement(j).norm());
  const OrcaSolution<D> sol =
      orca_velocity<D>(position, velocity, displacement(preferred), max_speed,
                       graph_neighbours<D>(in, i, position), orca_params(env.spec()));
  // the closest displacement; among equally close ones the lowest exact cost, then the first
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> tied;
  for (int j = 0; j < nc; ++j) {
    const double d2 = (displacement(j) - sol.velocity).squaredNorm();
    if (d2 < best) {
      best = d2;
      tied.assign(1, j);
    } else if (d2 == best) {
      tied.push_back(j);
    }
  }
  if (tied.size() > 1) make_all_exact(costs);
  ActionChoice c;
  c.candidate = *std::min_element(tied.begin(), tied.end(), [&](int x, int y) {
    return costs.cost[x] < costs.cost[y] || (costs.cost[x] == costs.cost[y] && x < y);
  });
  c.admissible = sol.feasible;
  return c;
}

class OrcaMethod final : public Method {
 public:
  const char* name() const override { return "orca"; }
  const char* help() const override {
    return "Optimal Reciprocal Collision Avoidance over the graph's neighbours, the candidate "
           "closest to its velocity (needs no model)";
  }
  Status applies(const EnvSpec& spec) const override {
    if (!spec.velocity || !spec.positions_as_state || (spec.pos_dim != 2 && spec.pos_dim != 3))
      return Error{"ORCA works on agents' positions and velocities in the plane or in space; the " +
                   spec.name + " env's state is " + spec.state_kind + " (use greedy or a CAM)"};
    return Ok{};
  }
  void act(const ActInput& in, int first, int n, PolicyScratch& s, float* actions,
           ActionChoice* choices) const override {
    const int nc = in.config.candidates, A = in.env.spec().action_dim;
    assert(nc >= 1 && n >= 1);
    draw_candidates(in.env, in.ep, in.config.preferred_candidate, in.case_seed, in.step, nc, first,
                    n, s);
    for (int b = 0; b < n; ++b) {
      const ActionChoice c = in.env.spec().pos_dim == 2 ? orca_choice<2>(in, first, b, s)
                                                         : orca_choice<3>(in, first, b, s);
      emit_choice(A, nc, b, c, s, actions, choices);
    }
  }
};

}  // namespace

const Method& orca_method() {
  static const OrcaMethod m;
  return m;
}

}  // namespace camx
