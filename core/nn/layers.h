// The layer vocabulary every network of camx is written in, the inference kernels and the exact
// gradients alike: row-major matrices, a Linear layer as PyTorch stores it, the two-layer MLP,
// their forward and reverse pieces over the rows of a batch, and the reference's initialisation.
// Templated on the scalar so that tests can check the float code in double precision.
#pragma once

#include <Eigen/Core>

#include "core/base/rng.h"

namespace camx {

template <class T>
using MatT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using VecT = Eigen::Matrix<T, Eigen::Dynamic, 1>;
using MatR = MatT<float>;
using VecF = VecT<float>;

// y = W x + b, W stored (out x in) row-major as in PyTorch
template <class T>
struct LinearT {
  MatT<T> w;   // (out x in)
  VecT<T> b;   // (out)
  MatT<T> wt;  // (in x out): w transposed for the inference kernels' row-block products, filled
               // by CamModel::finalize (empty in parameter sets)
  int in() const { return static_cast<int>(w.cols()); }
  int out() const { return static_cast<int>(w.rows()); }
};

// Lin(in, hidden) - ReLU - Lin(hidden, out)
template <class T>
struct Mlp2T {
  LinearT<T> l0, l2;
};

using Linear = LinearT<float>;
using Mlp2 = Mlp2T<float>;

// y = x W^T + b over the rows of x
template <class T>
inline MatT<T> lin(const LinearT<T>& l, const MatT<T>& x) {
  MatT<T> y = x * l.w.transpose();
  y.rowwise() += l.b.transpose();
  return y;
}

template <class T>
inline MatT<T> relu(const MatT<T>& x) {
  return x.cwiseMax(T(0));
}

// y = lin(x): dy => grads of l (unless g is null) and dx (when wanted)
template <class T>
inline void lin_back(const LinearT<T>& l, const MatT<T>& x, const MatT<T>& dy, LinearT<T>* g,
                     MatT<T>* dx) {
  if (g) {
    g->w.noalias() += dy.transpose() * x;
    g->b += dy.colwise().sum().transpose();
  }
  if (dx) *dx = dy * l.w;
}
template <class T>
inline void lin_back(const LinearT<T>& l, const MatT<T>& x, const MatT<T>& dy, LinearT<T>& g,
                     MatT<T>* dx) {
  lin_back(l, x, dy, &g, dx);
}

template <class T>
inline MatT<T> relu_back(const MatT<T>& pre, const MatT<T>& dy) {
  return (pre.array() > T(0)).select(dy, T(0));
}

// a two-layer MLP: l2(relu(l0(x)))
template <class T>
inline MatT<T> mlp(const Mlp2T<T>& m, const MatT<T>& x) {
  return lin(m.l2, relu(lin(m.l0, x)));
}

// a layer or an MLP in another scalar
template <class T, class S>
LinearT<T> cast_linear(const LinearT<S>& l) {
  return {l.w.template cast<T>(), l.b.template cast<T>(), {}};
}
template <class T, class S>
Mlp2T<T> cast_mlp(const Mlp2T<S>& m) {
  return {cast_linear<T>(m.l0), cast_linear<T>(m.l2)};
}

// PyTorch's default initialisation, U(+-1/sqrt(in)) for the weights, then the biases, drawn
// from rng
void init_linear(Linear& l, int in, int out, Stream& rng);
void init_mlp(Mlp2& m, int in, int hid, int out, Stream& rng);

}  // namespace camx
