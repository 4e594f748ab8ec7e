#include "core/cam_grad.h"

#include <cassert>
#include <limits>

namespace camx {

namespace {

template <class T>
void zero_like(LinearP<T>& z, const LinearP<T>& l) {
  z.w = MatT<T>::Zero(l.w.rows(), l.w.cols());
  z.b = VecT<T>::Zero(l.b.size());
}

template <class T>
CamTape<T> record(const CamParams<T>& p, const GraphBatch& b) {
  CamTape<T> f;
  f.G = b.n_graphs;
  f.N = b.offset[b.n_graphs];
  f.H = p.hidden;
  f.K = p.layers;
  const int G = f.G, N = f.N, H = f.H, K = f.K, E = p.edge_dim, A = p.action_dim;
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
    // per-type max (zero for a missing type), then the max over types
    std::vector<int> win(static_cast<size_t>(G) * H, -1);
    for (int g = 0; g < G; ++g) {
      for (int d = 0; d < H; ++d) {
        T best[2] = {T(0), T(0)};
        int arg[2] = {-1, -1};
        for (int e = b.offset[g]; e < b.offset[g + 1]; ++e) {
          const int t = b.type[e] == 0 ? 0 : 1;
          if (arg[t] < 0 || msg(e, d) > best[t]) {
            best[t] = msg(e, d);
            arg[t] = e;
          }
        }
        // a missing type takes part as the zero vector (index -1)
        const T va = arg[0] >= 0 ? best[0] : T(0), vo = arg[1] >= 0 ? best[1] : T(0);
        const int who = va >= vo ? arg[0] : arg[1];
        f.m(g, d) += va >= vo ? va : vo;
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
  f.xa.resize(G, H + A);
  for (int g = 0; g < G; ++g) {
    f.xa.row(g).head(H) = f.m.row(g);
    for (int a = 0; a < A; ++a) f.xa(g, H + a) = static_cast<T>(b.action[static_cast<size_t>(g) * A + a]);
  }
  f.y = lin(p.field.l0, f.xa);
  f.phi = lin(p.field.l2, relu(f.y)).col(0);
  return f;
}

}  // namespace

namespace {

// a model or a parameter set (both name their networks alike) => parameters of scalar T
template <class T, class Src>
CamParams<T> convert(const Src& src) {
  CamParams<T> q;
  q.hidden = src.hidden;
  q.layers = src.layers;
  q.edge_dim = src.edge_dim;
  q.action_dim = src.action_dim;
  auto conv = [](const auto& m) {
    Mlp2P<T> d;
    d.l0.w = m.l0.w.template cast<T>();
    d.l0.b = m.l0.b.template cast<T>();
    d.l2.w = m.l2.w.template cast<T>();
    d.l2.b = m.l2.b.template cast<T>();
    return d;
  };
  q.embed = conv(src.embed);
  q.edge_embed = conv(src.edge_embed);
  q.field = conv(src.field);
  for (int k = 0; k < src.layers; ++k) {
    q.fx.push_back(conv(src.fx[k]));
    q.edge_mlp.push_back(conv(src.edge_mlp[k]));
  }
  return q;
}

}  // namespace

CamParams<float> params_of(const CamModel& m) { return convert<float>(m); }

template <class T>
CamParams<T> cast_params(const CamParams<float>& p) {
  return convert<T>(p);
}

void set_params(CamModel& m, const CamParams<float>& p) {
  auto put = [](Mlp2& d, const Mlp2P<float>& s) {
    d.l0.w = s.l0.w;
    d.l0.b = s.l0.b;
    d.l2.w = s.l2.w;
    d.l2.b = s.l2.b;
  };
  put(m.embed, p.embed);
  put(m.edge_embed, p.edge_embed);
  put(m.field, p.field);
  for (int k = 0; k < m.layers; ++k) {
    put(m.fx[k], p.fx[k]);
    put(m.edge_mlp[k], p.edge_mlp[k]);
  }
  m.finalize();
}

template <class T>
CamTape<T> cam_record(const CamParams<T>& p, const GraphBatch& b) {
  return record(p, b);
}

template <class T>
VecT<T> cam_forward(const CamParams<T>& p, const GraphBatch& b) {
  return record(p, b).phi;
}

template <class T>
void cam_backward(const CamParams<T>& p, const CamTape<T>& f,
                  const VecT<T>& dphi, CamParams<T>& grad) {
  const int G = f.G, N = f.N, H = f.H, K = f.K;
  assert(dphi.size() == G);
  // head: phi = l2(relu(l0([h, a])))
  MatT<T> dout = dphi;  // (G x 1)
  MatT<T> dr;
  lin_back(p.field.l2, relu(f.y), dout, grad.field.l2, &dr);
  MatT<T> dxa;
  lin_back(p.field.l0, f.xa, relu_back(f.y, dr), grad.field.l0, &dxa);
  MatT<T> dm = dxa.leftCols(H);           // (G x H) gradient of m_{k+1}
  MatT<T> dn = MatT<T>::Zero(N, H);       // gradient of the edge states leaving layer k
  for (int k = K - 1; k >= 0; --k) {
    if (k < K - 1) {
      // n_{k+1} = n_k + l2(relu(l0([n_k, m_{k+1}])))
      MatT<T> dq;
      lin_back(p.edge_mlp[k].l2, relu(f.pu[k]), dn, grad.edge_mlp[k].l2, &dq);
      MatT<T> dc;
      lin_back(p.edge_mlp[k].l0, f.c[k], relu_back(f.pu[k], dq), grad.edge_mlp[k].l0, &dc);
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
    lin_back(p.fx[k].l2, f.v[k], dmsg, grad.fx[k].l2, &dv);
    MatT<T> dnk;
    lin_back(p.fx[k].l0, f.n[k], relu_back(f.u[k], dv), grad.fx[k].l0, &dnk);
    dn += dnk;
  }
  // edge embedding
  MatT<T> da;
  lin_back(p.edge_embed.l2, relu(f.ze), dn, grad.edge_embed.l2, &da);
  lin_back(p.edge_embed.l0, f.x, relu_back(f.ze, da), grad.edge_embed.l0, static_cast<MatT<T>*>(nullptr));
  // node embedding of [1, 0, 0], shared by every graph
  const VecT<T> dm0 = dm.colwise().sum().transpose();
  const VecT<T> am = f.zm.cwiseMax(T(0));
  grad.embed.l2.w.noalias() += dm0 * am.transpose();
  grad.embed.l2.b += dm0;
  const VecT<T> dzm = (f.zm.array() > T(0)).select(p.embed.l2.w.transpose() * dm0, T(0));
  grad.embed.l0.w.col(0) += dzm;
  grad.embed.l0.b += dzm;
}

template CamParams<float> cast_params<float>(const CamParams<float>&);
template CamParams<double> cast_params<double>(const CamParams<float>&);
template struct CamParams<float>;
template struct CamParams<double>;
template VecT<float> cam_forward<float>(const CamParams<float>&, const GraphBatch&);
template VecT<double> cam_forward<double>(const CamParams<double>&, const GraphBatch&);
template CamTape<float> cam_record<float>(const CamParams<float>&, const GraphBatch&);
template CamTape<double> cam_record<double>(const CamParams<double>&, const GraphBatch&);
template void cam_backward<float>(const CamParams<float>&, const CamTape<float>&, const VecT<float>&, CamParams<float>&);
template void cam_backward<double>(const CamParams<double>&, const CamTape<double>&, const VecT<double>&, CamParams<double>&);

}  // namespace camx
