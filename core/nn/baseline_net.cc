#include "core/nn/baseline_net.h"

#include <cassert>

namespace camx {

template <class T>
RlNetParams<T> cast_rl_net(const RlNetParams<float>& p) {
  RlNetParams<T> q;
  cast_body<T>(p, q);
  q.action_in = p.action_in;
  q.out = p.out;
  q.squash = p.squash;
  q.pool = p.pool;
  q.head = cast_mlp<T>(p.head);
  return q;
}

RlNetParams<float> make_random_rl_net(int hidden, int layers, int edge_dim, int action_in, int out,
                                      bool squash, uint64_t seed, bool pool) {
  RlNetParams<float> p;
  static_cast<GnnParams<float>&>(p) = make_random_gnn(hidden, layers, edge_dim, seed);
  p.action_in = action_in;
  p.out = out;
  p.squash = squash;
  p.pool = pool;
  p.head = make_random_mlp(p.head_in(), hidden, out, seed);
  return p;
}

template <class T>
RlTape<T> rl_record(const RlNetParams<T>& p, const GraphBatch& b) {
  RlTape<T> f;
  f.body = gnn_record<T>(p, b, kRlEdgeTypes);
  const int G = f.body.G, H = p.hidden, A = p.action_in, P = p.pool ? H : 0;
  assert(A == 0 || b.action_dim == A);
  f.in.resize(G, H + P + A);
  f.in.leftCols(H) = f.body.m;
  if (p.pool) {
    // the max of h over each group, and the graph that gave it
    f.pool_from.assign(static_cast<size_t>(G) * H, 0);
    const int groups = b.group.empty() ? G : static_cast<int>(b.group.size()) - 1;
    for (int k = 0; k < groups; ++k) {
      const int lo = b.group.empty() ? k : b.group[k],
                hi = b.group.empty() ? k + 1 : b.group[k + 1];
      for (int c = 0; c < H; ++c) {
        int arg = lo;
        for (int g = lo + 1; g < hi; ++g)
          if (f.body.m(g, c) > f.body.m(arg, c)) arg = g;
        for (int g = lo; g < hi; ++g) {
          f.in(g, H + c) = f.body.m(arg, c);
          f.pool_from[static_cast<size_t>(g) * H + c] = arg;
        }
      }
    }
  }
  for (int g = 0; g < G; ++g) {
    for (int a = 0; a < A; ++a)
      f.in(g, H + P + a) = static_cast<T>(b.action[static_cast<size_t>(g) * A + a]);
  }
  f.pre = lin(p.head.l0, f.in);
  f.y = lin(p.head.l2, relu(f.pre));
  if (p.squash) f.y = f.y.array().tanh().matrix();
  return f;
}

template <class T>
MatT<T> rl_forward(const RlNetParams<T>& p, const GraphBatch& b) {
  return rl_record(p, b).y;
}

template <class T>
void rl_backward(const RlNetParams<T>& p, const RlTape<T>& f, const MatT<T>& dy,
                 RlNetParams<T>* grad, MatT<T>* daction, MatT<T>* dfeature) {
  const int H = p.hidden;
  assert(dy.rows() == f.body.G && dy.cols() == p.out);
  // tanh' = 1 - y^2
  const MatT<T> dz = p.squash ? MatT<T>(dy.array() * (T(1) - f.y.array().square())) : dy;
  MatT<T> dr;
  lin_back(p.head.l2, relu(f.pre), dz, grad ? &grad->head.l2 : nullptr, &dr);
  MatT<T> din;
  lin_back(p.head.l0, f.in, relu_back(f.pre, dr), grad ? &grad->head.l0 : nullptr, &din);
  if (daction) *daction = din.rightCols(p.action_in);
  if (!grad && !dfeature) return;
  MatT<T> dm = din.leftCols(H);
  if (p.pool) {
    // each pooled value's gradient goes to the graph that gave it
    for (int g = 0; g < f.body.G; ++g)
      for (int c = 0; c < H; ++c)
        dm(f.pool_from[static_cast<size_t>(g) * H + c], c) += din(g, H + c);
  }
  gnn_backward<T>(p, f.body, std::move(dm), grad, dfeature);
}

bool add_goal_edges(const Env& env, const Episode& ep, const SwarmGraph& g, SwarmGraph& out) {
  const int N = g.n_agents, E = g.edge_dim;
  std::vector<float> goal(E);
  out.n_agents = N;
  out.edge_dim = E;
  out.n_edges = g.n_edges + N;
  out.offset.assign(N + 1, 0);
  out.source.clear();
  out.type.clear();
  out.feature.clear();
  for (int i = 0; i < N; ++i) {
    if (!env.goal_edge(ep, i, goal.data())) return false;
    const int lo = g.offset[i], hi = g.offset[i + 1];
    out.source.insert(out.source.end(), g.source.begin() + lo, g.source.begin() + hi);
    out.type.insert(out.type.end(), g.type.begin() + lo, g.type.begin() + hi);
    out.feature.insert(out.feature.end(), g.feature.begin() + static_cast<size_t>(lo) * E,
                       g.feature.begin() + static_cast<size_t>(hi) * E);
    out.source.push_back(i);
    out.type.push_back(kGoalEdge);
    out.feature.insert(out.feature.end(), goal.begin(), goal.end());
    out.offset[i + 1] = static_cast<int>(out.type.size());
  }
  return true;
}

void append_state(GraphBatch& b, const SwarmGraph& g) {
  if (b.offset.empty()) b.offset.assign(1, 0);
  if (b.group.empty()) b.group.assign(1, 0);
  const int e0 = b.offset.back();
  b.edge_dim = g.edge_dim;
  for (int i = 0; i < g.n_agents; ++i) b.offset.push_back(e0 + g.offset[i + 1]);
  b.feature.insert(b.feature.end(), g.feature.begin(), g.feature.end());
  b.type.insert(b.type.end(), g.type.begin(), g.type.end());
  b.n_graphs += g.n_agents;
  b.group.push_back(b.n_graphs);
}

GraphBatch goal_batch(const Env& env, const Episode& ep, const SwarmGraph& g, int first, int n) {
  const int E = g.edge_dim;
  GraphBatch b;
  b.n_graphs = n;
  b.edge_dim = E;
  b.offset.assign(n + 1, 0);
  const int lo = g.offset[first], hi = g.offset[first + n];
  b.feature.reserve(static_cast<size_t>(hi - lo + n) * E);
  b.type.reserve(hi - lo + n);
  std::vector<float> goal(E);
  for (int k = 0; k < n; ++k) {
    const int i = first + k, a = g.offset[i], z = g.offset[i + 1];
    b.feature.insert(b.feature.end(), g.feature.begin() + static_cast<size_t>(a) * E,
                     g.feature.begin() + static_cast<size_t>(z) * E);
    b.type.insert(b.type.end(), g.type.begin() + a, g.type.begin() + z);
    [[maybe_unused]] const bool has = env.goal_edge(ep, i, goal.data());
    assert(has);
    b.feature.insert(b.feature.end(), goal.begin(), goal.end());
    b.type.push_back(kGoalEdge);
    b.offset[k + 1] = static_cast<int>(b.type.size());
  }
  return b;
}

template RlNetParams<float> cast_rl_net<float>(const RlNetParams<float>&);
template RlNetParams<double> cast_rl_net<double>(const RlNetParams<float>&);
template RlTape<float> rl_record<float>(const RlNetParams<float>&, const GraphBatch&);
template RlTape<double> rl_record<double>(const RlNetParams<double>&, const GraphBatch&);
template MatT<float> rl_forward<float>(const RlNetParams<float>&, const GraphBatch&);
template MatT<double> rl_forward<double>(const RlNetParams<double>&, const GraphBatch&);
template void rl_backward<float>(const RlNetParams<float>&, const RlTape<float>&,
                                 const MatT<float>&, RlNetParams<float>*, MatT<float>*,
                                 MatT<float>*);
template void rl_backward<double>(const RlNetParams<double>&, const RlTape<double>&,
                                  const MatT<double>&, RlNetParams<double>*, MatT<double>*,
                                  MatT<double>*);

}  // namespace camx
