#include "core/nn/cam_backprop.h"

#include <cassert>

namespace camx {

namespace {

template <class T>
CamTape<T> record(const CamParams<T>& p, const GraphBatch& b) {
  CamTape<T> f;
  f.body = gnn_record<T>(p, b, 2);
  const int G = f.body.G, H = p.hidden, A = p.action_dim;
  f.xa.resize(G, H + A);
  for (int g = 0; g < G; ++g) {
    f.xa.row(g).head(H) = f.body.m.row(g);
    for (int a = 0; a < A; ++a)
      f.xa(g, H + a) = static_cast<T>(b.action[static_cast<size_t>(g) * A + a]);
  }
  f.y = lin(p.field.l0, f.xa);
  f.phi = lin(p.field.l2, relu(f.y)).col(0);
  return f;
}

// a model or a parameter set (both name their networks alike) => parameters of scalar T
template <class T, class Src>
CamParams<T> convert(const Src& src) {
  CamParams<T> q;
  cast_body<T>(src, q);
  q.action_dim = src.action_dim;
  q.field = cast_mlp<T>(src.field);
  return q;
}

}  // namespace

CamParams<float> params_of(const CamModel& m) { return convert<float>(m); }

template <class T>
CamParams<T> cast_params(const CamParams<float>& p) {
  return convert<T>(p);
}

void set_params(CamModel& m, const CamParams<float>& p) {
  auto put = [](Mlp2& d, const Mlp2T<float>& s) {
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
void cam_backward(const CamParams<T>& p, const CamTape<T>& f, const VecT<T>& dphi,
                  CamParams<T>& grad) {
  assert(dphi.size() == f.body.G);
  // head: phi = l2(relu(l0([h, a])))
  MatT<T> dout = dphi;  // (G x 1)
  MatT<T> dr;
  lin_back(p.field.l2, relu(f.y), dout, grad.field.l2, &dr);
  MatT<T> dxa;
  lin_back(p.field.l0, f.xa, relu_back(f.y, dr), grad.field.l0, &dxa);
  gnn_backward<T>(p, f.body, dxa.leftCols(p.hidden), &grad);
}

template CamParams<float> cast_params<float>(const CamParams<float>&);
template CamParams<double> cast_params<double>(const CamParams<float>&);
template struct CamParams<float>;
template struct CamParams<double>;
template VecT<float> cam_forward<float>(const CamParams<float>&, const GraphBatch&);
template VecT<double> cam_forward<double>(const CamParams<double>&, const GraphBatch&);
template CamTape<float> cam_record<float>(const CamParams<float>&, const GraphBatch&);
template CamTape<double> cam_record<double>(const CamParams<double>&, const GraphBatch&);
template void cam_backward<float>(const CamParams<float>&, const CamTape<float>&,
                                  const VecT<float>&, CamParams<float>&);
template void cam_backward<double>(const CamParams<double>&, const CamTape<double>&,
                                   const VecT<double>&, CamParams<double>&);

}  // namespace camx
