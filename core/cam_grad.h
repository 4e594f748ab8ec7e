// Reverse-mode gradients of the CAM network (SPEC section 2) over batches of graphs, for
// training. Templated on the scalar so that tests can check the float code against finite
// differences in double precision.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/cam_model.h"

namespace camx {

template <class T>
using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;

template <class T>
struct LinearP {
  MatT<T> w;  // (out x in)
  VecT<T> b;  // (out)
};

// the layer pieces of the forward and reverse passes (also the MLP CAM's): y = x W^T + b over
// the rows of x
template <class T>
inline MatT<T> lin(const LinearP<T>& l, const MatT<T>& x) {
  MatT<T> y = x * l.w.transpose();
  y.rowwise() += l.b.transpose();
  return y;
}

template <class T>
inline MatT<T> relu(const MatT<T>& x) {
  return x.cwiseMax(T(0));
}

// y = lin(x): dy => grads of l, and dx (when wanted)
template <class T>
inline void lin_back(const LinearP<T>& l, const MatT<T>& x, const MatT<T>& dy, LinearP<T>& g,
              MatT<T>* dx) {
  g.w.noalias() += dy.transpose() * x;
  g.b += dy.colwise().sum().transpose();
  if (dx) *dx = dy * l.w;
}

template <class T>
inline MatT<T> relu_back(const MatT<T>& pre, const MatT<T>& dy) {
  return (pre.array() > T(0)).select(dy, T(0));
}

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

template <class T>
struct Mlp2P {
  LinearP<T> l0, l2;
};

// The trainable parameters (the shared fx once per layer), or their gradients.
template <class T>
struct CamParams {
  int hidden = 0, layers = 0, edge_dim = 0, action_dim = 0;
  Mlp2P<T> embed, edge_embed, field;
  std::vector<Mlp2P<T>> fx, edge_mlp;  // (layers)

  // the same shapes, all zero
  CamParams zeros_like() const { return zeros_of(*this); }
  // calls f(w) for every weight and bias array (a fixed order: the flat parameter layout)
  template <class F>
  void for_each(F&& f) {
    visit(*this, f);
  }
  template <class F>
  void for_each(F&& f) const {
    visit(*this, f);
  }
  int64_t size() const { return value_count(*this); }

 private:
  template <class P, class F>
  static void visit(P& p, F& f) {
    auto mlp = [&](auto& m) {
      f(m.l0.w);
      f(m.l0.b);
      f(m.l2.w);
      f(m.l2.b);
    };
    mlp(p.embed);
    mlp(p.edge_embed);
    for (int k = 0; k < p.layers; ++k) {
      mlp(p.fx[k]);
      mlp(p.edge_mlp[k]);
    }
    mlp(p.field);
  }
};

CamParams<float> params_of(const CamModel& model);
template <class T>
CamParams<T> cast_params(const CamParams<float>& p);
// writes parameters back into a model (weights, derived members), metadata kept
void set_params(CamModel& model, const CamParams<float>& p);

// A batch of graphs, each the full incoming graph of one ego agent, with one action each.
struct GraphBatch {
  int n_graphs = 0;
  int edge_dim = 0, action_dim = 0;
  std::vector<int> offset;      // (n_graphs + 1) graph g owns edges [offset[g], offset[g+1])
  std::vector<float> feature;   // (n_edges x E)
  std::vector<uint8_t> type;    // (n_edges)
  std::vector<float> action;    // (n_graphs x A)
};

// The forward pass of one batch with everything its backward pass needs.
template <class T>
struct CamTape {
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
  MatT<T> m;                          // (G x H) h
  MatT<T> xa, y;                      // (G x (H+A)), (G x H) head input and pre-activation
  VecT<T> phi;                        // (G) the output
};

// the forward pass: tape.phi holds phi of every graph of the batch (n_graphs)
template <class T>
CamTape<T> cam_record(const CamParams<T>& p, const GraphBatch& batch);

// phi of every graph of the batch (n_graphs).
template <class T>
VecT<T> cam_forward(const CamParams<T>& p, const GraphBatch& batch);

// the gradient of sum_g dphi[g] * phi[g] added into grad, from a recorded forward pass
template <class T>
void cam_backward(const CamParams<T>& p, const CamTape<T>& tape,
                  const VecT<T>& dphi, CamParams<T>& grad);

}  // namespace camx
