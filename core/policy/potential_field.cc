#include "core/policy/potential_field.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

namespace camx {

namespace {

// the reference's non-learned baseline: 0.03 x the preference cost plus 0.1 (1/d - 1/D)^2 for
// every neighbour (agent or obstacle; obstacles only without field_agents) within D of the next
// position, d at least field_min_distance
struct Field {
  const ActInput& in;
  int P;
  float D;
  int obstacle_rows;

  explicit Field(const ActInput& a)
      : in(a),
        P(a.env.spec().pos_dim),
        D(a.env.spec().field_radius),
        obstacle_rows(
            a.ep.n_obstacles > 0 ? static_cast<int>(a.ep.obstacle.size()) / a.ep.n_obstacles : 0) {}

  // edge e's neighbour when the field counts it: its position in q, and how many of the
  // position's dimensions the distance uses (an obstacle has fewer rows than the position
  // when it is a vertical cylinder); 0 when the field ignores it
  int neighbour(int e, float* q) const {
    const Episode& ep = in.ep;
    const int src = in.graph.source[e];
    const bool agent = in.graph.type[e] == kAgentEdge;
    if (agent && !in.config.field_agents) return 0;
    const int dims = agent ? P : std::min(P, obstacle_rows);
    for (int d = 0; d < dims; ++d)
      q[d] = agent ? ep.var(d)[src] : ep.obstacle[static_cast<size_t>(d) * ep.n_obstacles + src];
    return dims;
  }

  // agent i's field terms at the next positions pos (m x P) added to cost (m), in edge order
  void add(int i, const float* pos, int m, float* cost) const {
    const SwarmGraph& graph = in.graph;
    for (int e = graph.offset[i]; e < graph.offset[i + 1]; ++e) {
      float q[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // P <= 8 (checked by the planners)
      const int dims = neighbour(e, q);
      if (dims == 0) continue;
      for (int j = 0; j < m; ++j) {
        float d2 = 0;
        for (int d = 0; d < dims; ++d) {
          const float v = pos[static_cast<size_t>(j) * P + d] - q[d];
          d2 += v * v;
        }
        if (d2 < D * D) {
          const float w = 1.0f / std::max(std::sqrt(d2), in.config.field_min_distance) - 1.0f / D;
          cost[j] += 0.1f * w * w;
        }
      }
    }
  }

  // false: no neighbour of agent i is within D of any position it can reach in one step (its
  // current distance minus the env's step reach, in double with room for the float distances
  // of add), so every field term is zero and the next positions are not needed
  bool in_reach(int i) const {
    const Episode& ep = in.ep;
    const SwarmGraph& graph = in.graph;
    const double reach = in.env.step_reach(ep, i);
    if (!(reach < std::numeric_limits<float>::max())) return true;
    const double far = (D + reach) * (1 + 1e-5) + 1e-5;
    for (int e = graph.offset[i]; e < graph.offset[i + 1]; ++e) {
      float q[8];
      const int dims = neighbour(e, q);
      if (dims == 0) continue;
      double d2 = 0;
      for (int d = 0; d < dims; ++d)
        d2 += (double(ep.var(d)[i]) - q[d]) * (double(ep.var(d)[i]) - q[d]);
      if (!(d2 > far * far)) return true;
    }
    return false;
  }
};

// Block agent b's totals from estimated costs made exact where the choice depends on them. A
// total from an estimated cost is off by at most 0.03 err from the multiplication plus 2^-23 of
// the largest partial sum for each of its K + 1 roundings (the terms are positive: the partial
// sums are at most the total). B below is that with a factor 3 to spare. A candidate whose
// total's lower bound is above the lowest upper bound cannot have the lowest exact total; the
// others are made exact.
void make_totals_exact(const Field& f, int first, int b, bool field, PolicyScratch& s) {
  const int nc = f.in.config.candidates, i = first + b, P = f.P;
  const SwarmGraph& graph = f.in.graph;
  float* cost = s.cost.data() + static_cast<size_t>(b) * nc;
  const float* err = s.cost_err.data() + static_cast<size_t>(b) * nc;
  const float per_rounding = (graph.offset[i + 1] - graph.offset[i] + 1) * 0x1p-23f;
  auto B = [&](int j) {
    return 3.0f * (0.0301f * err[j] + per_rounding * (1.01f * cost[j] + 0.0301f * err[j]));
  };
  float upper = std::numeric_limits<float>::infinity();
  for (int j = 0; j < nc; ++j) upper = std::min(upper, cost[j] + B(j));
  s.window.clear();
  for (int j = 0; j < nc; ++j)
    if (cost[j] - B(j) <= upper) s.window.push_back(j);
  make_window_exact(lazy_costs(f.in.env, f.in.ep, nc, first, b, s), s);
  const int m = static_cast<int>(s.window.size());
  s.window_pos.resize(static_cast<size_t>(m) * P);
  for (int k = 0; k < m; ++k) {
    s.window_cost[k] *= 0.03f;
    if (field)
      std::memcpy(s.window_pos.data() + static_cast<size_t>(k) * P,
                  s.next_pos.data() + static_cast<size_t>(s.window[k]) * P, sizeof(float) * P);
  }
  if (field) f.add(i, s.window_pos.data(), m, s.window_cost.data());
  for (int k = 0; k < m; ++k) cost[s.window[k]] = s.window_cost[k];
}

// the field's totals of the block's candidates => s.cost
void field_costs(const ActInput& in, int first, int n, PolicyScratch& s) {
  const Field f(in);
  const int A = in.env.spec().action_dim, nc = in.config.candidates;
  s.next_pos.resize(static_cast<size_t>(nc) * f.P);
  for (int b = 0; b < n; ++b) {
    const int i = first + b;
    float* cost = s.cost.data() + static_cast<size_t>(b) * nc;
    const bool field = f.in_reach(i);
    if (field)
      in.env.next_positions(in.ep, i, s.cand.data() + static_cast<size_t>(b) * nc * A, nc,
                            s.next_pos.data());
    for (int j = 0; j < nc; ++j) cost[j] *= 0.03f;
    if (field) f.add(i, s.next_pos.data(), nc, cost);
    if (s.estimated[b]) make_totals_exact(f, first, b, field, s);
  }
}

class PotentialFieldMethod final : public LowestCostMethod {
 public:
  const char* name() const override { return "potential-field"; }
  const char* help() const override {
    return "the reference's non-learned baseline: preference plus repulsion from neighbours "
           "(needs no model)";
  }
  Status applies(const EnvSpec& spec) const override {
    if (!spec.positions_as_state)
      return Error{"the potential-field baseline works on positions; the " + spec.name +
                   " env's state is " + spec.state_kind + " (use greedy or a CAM)"};
    return Ok{};
  }

 private:
  void costs(const ActInput& in, int first, int n, PolicyScratch& s) const override {
    field_costs(in, first, n, s);
  }
};

}  // namespace

const Method& potential_field_method() {
  static const PotentialFieldMethod m;
  return m;
}

}  // namespace camx
