// The message-passing body that the CAM and the learned baselines' networks share (SPEC
// section 2): edge and node embeddings, K layers of per-type max aggregation into the ego agent
// with residual node and edge updates. Its output is the ego agent's node vector h, one per
// graph. Reverse mode over batches of graphs, templated on the scalar so that tests can check the
// float code against finite differences in double precision.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/base/rng.h"
#include "core/nn/layers.h"

namespace camx {

// any parameter set with for_each over its arrays: a copy with every array zero, and the number
// of values
template <class P>
P zeros_of(const P& p) {
  P z = p;
  z.for_each([](auto& a) { a.setZero(); });
  return z;
}
template <class P>
int64_t value_count(const P& p) {
  int64_t n = 0;
  p.for_each([&](const auto& a) { n += a.size(); });
  return n;
}

// f(d, s, n) over the matching arrays of two parameter sets of one shape (d from dst, s from src)
template <class P, class F>
void zip_arrays(P& dst, const P& src, F&& f) {
  std::vector<const float*> from;
  src.for_each([&](const auto& a) { from.push_back(a.data()); });
  size_t k = 0;
  dst.for_each([&](auto& a) { f(a.data(), from[k++], a.size()); });
}

// for_each (every weight and bias array, in the flat parameter order), zeros_like and size of a
// parameter set: Derived provides `template <class P, class F> static void visit(P&, F&)`
template <class Derived>
struct ParamSet {
  Derived zeros_like() const { return zeros_of(self()); }
  template <class F>
  void for_each(F&& f) {
    Derived::visit(static_cast<Derived&>(*this), f);
  }
  template <class F>
  void for_each(F&& f) const {
    Derived::visit(self(), f);
  }
  int64_t size() const { return value_count(self()); }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

// The body's parameters (the shared fx once per layer), or their gradients.
template <class T>
struct GnnParams {
  int hidden = 0, layers = 0, edge_dim = 0;
  Mlp2T<T> embed, edge_embed;
  std::vector<Mlp2T<T>> fx, edge_mlp;  // (layers)

 protected:
  // calls f(w) for every array of the body, in the flat parameter order
  template <class P, class F>
  static void visit_body(P& p, F& f) {
    visit_mlp(p.embed, f);
    visit_mlp(p.edge_embed, f);
    for (int k = 0; k < p.layers; ++k) {
      visit_mlp(p.fx[k], f);
      visit_mlp(p.edge_mlp[k], f);
    }
  }
  template <class P, class F>
  static void visit_mlp(P& m, F& f) {
    f(m.l0.w);
    f(m.l0.b);
    f(m.l2.w);
    f(m.l2.b);
  }
};

// the body's part of dst from any source naming its networks alike (a CAM model, parameters)
template <class T, class Src>
void cast_body(const Src& src, GnnParams<T>& dst) {
  dst.hidden = src.hidden;
  dst.layers = src.layers;
  dst.edge_dim = src.edge_dim;
  dst.embed = cast_mlp<T>(src.embed);
  dst.edge_embed = cast_mlp<T>(src.edge_embed);
  dst.fx.clear();
  dst.edge_mlp.clear();
  for (int k = 0; k < src.layers; ++k) {
    dst.fx.push_back(cast_mlp<T>(src.fx[k]));
    dst.edge_mlp.push_back(cast_mlp<T>(src.edge_mlp[k]));
  }
}

// random parameters of a body (the reference's initialisation: U(+-1/sqrt(fan_in)))
GnnParams<float> make_random_gnn(int hidden, int layers, int edge_dim, uint64_t seed);
// a random MLP in -> hidden -> out, the same initialisation
Mlp2T<float> make_random_mlp(int in, int hidden, int out, uint64_t seed);

// A batch of graphs, each the full incoming graph of one ego agent, with one action each.
struct GraphBatch {
  int n_graphs = 0;
  int edge_dim = 0, action_dim = 0;
  std::vector<int> offset;     // (n_graphs + 1) graph g owns edges [offset[g], offset[g+1])
  std::vector<float> feature;  // (n_edges x E)
  std::vector<uint8_t> type;   // (n_edges)
  std::vector<float> action;   // (n_graphs x A)
  // (n_groups + 1) graphs group[k] .. group[k + 1] - 1 are the agents of one state (the DDPG
  // critic pools over them); empty: every graph is a group of its own
  std::vector<int> group;
};

// The body's forward pass of one batch with everything its backward pass needs.
template <class T>
struct GnnTape {
  int G = 0, N = 0, H = 0, K = 0;
  std::vector<int> graph_of;          // (N) graph of each edge
  MatT<T> x;                          // (N x E)
  MatT<T> ze;                         // (N x H) edge embedding pre-activation
  VecT<T> zm;                         // (H) node embedding pre-activation
  std::vector<MatT<T>> n;             // (K) edge states entering layer k, (N x H)
  std::vector<MatT<T>> u;             // (K) message pre-activations
  std::vector<MatT<T>> v;             // (K) message hidden
  std::vector<std::vector<int>> win;  // (K) (G x H) edge that won the max, -1 for zero
  std::vector<MatT<T>> c, pu;         // (K-1) edge update inputs [n, m] and pre-activations
  MatT<T> m;                          // (G x H) h of every graph
};

// The forward pass: tape.m holds h of every graph. Edge types are 0 .. types - 1 (the CAM's
// agent and obstacle edges: 2; the baselines' networks add the goal edge: 3); a type a graph
// lacks takes part in the max over types as the zero vector.
template <class T>
GnnTape<T> gnn_record(const GnnParams<T>& p, const GraphBatch& batch, int types);

// From dL/dh (G x H): the body's parameter gradients added into grad (unless it is null: the
// weights' products are then skipped) and, when dx is given, dL/d(edge features) (N x E).
template <class T>
void gnn_backward(const GnnParams<T>& p, const GnnTape<T>& tape, MatT<T> dm, GnnParams<T>* grad,
                  MatT<T>* dx = nullptr);

// the floating-point operations of the body's per-edge matrix products in gnn_record over
// n_edges edges (2 per multiply-add; the backward pass's are about twice these)
template <class T>
double gnn_record_flops(const GnnParams<T>& p, int64_t n_edges) {
  const double H = p.hidden, K = p.layers, hh = 2.0 * H * H;
  return static_cast<double>(n_edges) * (2.0 * p.edge_dim * H + hh + K * 2 * hh + (K - 1) * 3 * hh);
}

}  // namespace camx
