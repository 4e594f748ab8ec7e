#include "core/nn/gnn_backprop.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "core/base/rng.h"

namespace camx {

namespace {

Mlp2 random_mlp(int in, int hidden, int out, Stream& rng) {
  Mlp2 m;
  init_mlp(m, in, hidden, out, rng);
  return m;
}

}  // namespace

GnnParams<float> make_random_gnn(int hidden, int layers, int edge_dim, uint64_t seed) {
  GnnParams<float> p;
  p.hidden = hidden;
  p.layers = layers;
  p.edge_dim = edge_dim;
  Stream rng(seed, 0, 0, 0, StreamPurpose::kTrain);
  p.embed = random_mlp(3, hidden, hidden, rng);
  p.edge_embed = random_mlp(edge_dim, hidden, hidden, rng);
  for (int k = 0; k < layers; ++k) {
    p.fx.push_back(random_mlp(hidden, hidden, hidden, rng));
    p.edge_mlp.push_back(random_mlp(2 * hidden, hidden, hidden, rng));
  }
  return p;
}

Mlp2T<float> make_random_mlp(int in, int hidden, int out, uint64_t seed) {
  Stream rng(seed, 1, 0, 0, StreamPurpose::kTrain);
  return random_mlp(in, hidden, out, rng);
}

template <class T>
GnnTape<T> gnn_record(const GnnParams<T>& p, const GraphBatch& b, int types) {
  assert(types >= 1 && types <= 3);
  GnnTape<T> f;
  f.G = b.n_graphs;
  f.N = b.offset[b.n_graphs];
  f.H = p.hidden;
  f.K = p.layers;
  const int G = f.G, N = f.N, H = f.H, K = f.K, E = p.edge_dim;
  f.graph_of.resize(N);
  for (int g = 0; g < G; ++g) {
    for (int e = b.offset[g]; e < b.offset[g + 1]; ++e) f.graph_of[e] = g;
  }
  f.x = Eigen::Map<const MatT<float>>(b.feature.data(), N, E).template cast<T>();
  f.ze = lin(p.edge_embed.l0, f.x);
  MatT<T> nk = lin(p.edge_embed.l2, relu(f.ze));
  // agents start from the embedding of the one-hot [1, 0, 0]
  f.zm = p.embed.l0.w.col(0) + p.embed.l0.b;
  const VecT<T> m0 = p.embed.l2.w * f.zm.cwiseMax(T(0)) + p.embed.l2.b;
  f.m = m0.transpose().replicate(G, 1);
  for (int k = 0; k < K; ++k) {
    f.n.push_back(nk);
    f.u.push_back(lin(p.fx[k].l0, nk));
    f.v.push_back(relu(f.u.back()));
    const MatT<T> msg = lin(p.fx[k].l2, f.v.back());
    // per-type max (zero for a missing type), then the max over types (ties to the lower type)
    std::vector<int> win(static_cast<size_t>(G) * H, -1);
    // edges outer, features inner (rows are contiguous); each feature sees its edges in order
    std::vector<T> best(static_cast<size_t>(3) * H);
    std::vector<int> arg(static_cast<size_t>(3) * H);
    for (int g = 0; g < G; ++g) {
      std::fill(best.begin(), best.end(), T(0));
      std::fill(arg.begin(), arg.end(), -1);
      for (int e = b.offset[g]; e < b.offset[g + 1]; ++e) {
        const int t = b.type[e];
        assert(t < types);
        T* bt = best.data() + static_cast<size_t>(t) * H;
        int* at = arg.data() + static_cast<size_t>(t) * H;
        const T* row = msg.data() + static_cast<size_t>(e) * H;
        for (int d = 0; d < H; ++d) {
          if (at[d] < 0 || row[d] > bt[d]) {
            bt[d] = row[d];
            at[d] = e;
          }
        }
      }
      // a missing type takes part as the zero vector (index -1)
      for (int d = 0; d < H; ++d) {
        int who = arg[d];
        T top = best[d];
        for (int t = 1; t < types; ++t) {
          const size_t i = static_cast<size_t>(t) * H + d;
          if (best[i] > top) {
            top = best[i];
            who = arg[i];
          }
        }
        f.m(g, d) += top;
        win[static_cast<size_t>(g) * H + d] = who;
      }
    }
    f.win.push_back(std::move(win));
    if (k == K - 1) break;
    MatT<T> c(N, 2 * H);
    for (int e = 0; e < N; ++e) {
      c.row(e).head(H) = nk.row(e);
      c.row(e).tail(H) = f.m.row(f.graph_of[e]);
    }
    f.pu.push_back(lin(p.edge_mlp[k].l0, c));
    f.c.push_back(std::move(c));
    nk = nk + lin(p.edge_mlp[k].l2, relu(f.pu.back()));
  }
  return f;
}

template <class T>
void gnn_backward(const GnnParams<T>& p, const GnnTape<T>& f, MatT<T> dm, GnnParams<T>* grad,
                  MatT<T>* dx) {
  if (!grad && !dx) return;
  const int G = f.G, N = f.N, H = f.H, K = f.K;
  assert(dm.rows() == G && dm.cols() == H);
  MatT<T> dn = MatT<T>::Zero(N, H);  // gradient of the edge states leaving layer k
  for (int k = K - 1; k >= 0; --k) {
    if (k < K - 1) {
      // n_{k+1} = n_k + l2(relu(l0([n_k, m_{k+1}])))
      MatT<T> dq;
      lin_back(p.edge_mlp[k].l2, relu(f.pu[k]), dn, grad ? &grad->edge_mlp[k].l2 : nullptr, &dq);
      MatT<T> dc;
      lin_back(p.edge_mlp[k].l0, f.c[k], relu_back(f.pu[k], dq),
               grad ? &grad->edge_mlp[k].l0 : nullptr, &dc);
      dn += dc.leftCols(H);
      for (int e = 0; e < N; ++e) dm.row(f.graph_of[e]) += dc.row(e).tail(H);
    }
    // m_{k+1} = m_k + max: the gradient goes to the winning edge's message
    MatT<T> dmsg = MatT<T>::Zero(N, H);
    for (int g = 0; g < G; ++g) {
      for (int d = 0; d < H; ++d) {
        const int w = f.win[k][static_cast<size_t>(g) * H + d];
        if (w >= 0) dmsg(w, d) += dm(g, d);
      }
    }
    MatT<T> dv;
    lin_back(p.fx[k].l2, f.v[k], dmsg, grad ? &grad->fx[k].l2 : nullptr, &dv);
    MatT<T> dnk;
    lin_back(p.fx[k].l0, f.n[k], relu_back(f.u[k], dv), grad ? &grad->fx[k].l0 : nullptr,
             &dnk);
    dn += dnk;
  }
  // edge embedding
  MatT<T> da;
  lin_back(p.edge_embed.l2, relu(f.ze), dn, grad ? &grad->edge_embed.l2 : nullptr, &da);
  lin_back(p.edge_embed.l0, f.x, relu_back(f.ze, da), grad ? &grad->edge_embed.l0 : nullptr, dx);
  if (!grad) return;
  // node embedding of [1, 0, 0], shared by every graph
  const VecT<T> dm0 = dm.colwise().sum().transpose();
  const VecT<T> am = f.zm.cwiseMax(T(0));
  grad->embed.l2.w.noalias() += dm0 * am.transpose();
  grad->embed.l2.b += dm0;
  const VecT<T> dzm = (f.zm.array() > T(0)).select(p.embed.l2.w.transpose() * dm0, T(0));
  grad->embed.l0.w.col(0) += dzm;
  grad->embed.l0.b += dzm;
}

template GnnTape<float> gnn_record<float>(const GnnParams<float>&, const GraphBatch&, int);
template GnnTape<double> gnn_record<double>(const GnnParams<double>&, const GraphBatch&, int);
template void gnn_backward<float>(const GnnParams<float>&, const GnnTape<float>&, MatT<float>,
                                  GnnParams<float>*, MatT<float>*);
template void gnn_backward<double>(const GnnParams<double>&, const GnnTape<double>&, MatT<double>,
                                   GnnParams<double>*, MatT<double>*);

}  // namespace camx
