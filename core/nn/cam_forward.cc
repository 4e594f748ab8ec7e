#include "core/nn/cam_forward.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <limits>

#include "core/nn/score_kernel.h"

namespace camx {

namespace {

using MapR = Eigen::Map<MatR>;
using MapCR = Eigen::Map<const MatR>;

float* ensure(std::vector<float>& v, size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}

// X (rows x in) => Y (rows x out) = X W^T + b
void linear_rows(const Linear& l, const float* x, int rows, float* y) {
  MapR out(y, rows, l.out());
  out.noalias() = MapCR(x, rows, l.in()) * l.wt;
  out.rowwise() += l.b.transpose();
}

void relu(float* p, size_t n) {
  for (size_t i = 0; i < n; ++i) p[i] = std::max(p[i], 0.0f);
}

// X (rows x in) => Y (rows x out) = l2(relu(l0(X))); tmp holds (rows x hidden)
void mlp_rows(const Mlp2& m, const float* x, int rows, float* tmp, float* y) {
  linear_rows(m.l0, x, rows, tmp);
  relu(tmp, static_cast<size_t>(rows) * m.l0.out());
  linear_rows(m.l2, tmp, rows, y);
}

}  // namespace

void encode_subgraphs(const CamModel& model, const float* feature, const uint8_t* type, int n_edges,
                      const Subgraphs& sg, EncoderScratch& s, float* h_out) {
  const int H = model.hidden, K = model.layers;
  const int S = sg.count, R = sg.offset[S];
  assert(S >= 1);
  MapR m(h_out, S, H);
  m.rowwise() = model.m0.transpose();
  if (n_edges == 0 || R == 0) return;

  // what no subgraph changes: edge embeddings, layer-0 messages, the n-part of edge update 0
  float* n0 = ensure(s.n0, static_cast<size_t>(n_edges) * H);
  float* msg0 = ensure(s.msg0, static_cast<size_t>(n_edges) * H);
  float* tmp = ensure(s.tmp, static_cast<size_t>(std::max(n_edges, R)) * H);
  mlp_rows(model.edge_embed, feature, n_edges, tmp, n0);
  mlp_rows(model.fx[0], n0, n_edges, tmp, msg0);
  float* pre0 = nullptr;
  if (K > 1) {
    pre0 = ensure(s.pre0, static_cast<size_t>(n_edges) * H);
    MapR(pre0, n_edges, H).noalias() = MapCR(n0, n_edges, H) * model.edge_wn_t[0];
  }

  float* rows = ensure(s.rows, static_cast<size_t>(R) * H);  // edge state of each row
  float* msg = ensure(s.msg, static_cast<size_t>(R) * H);
  float* pre = ensure(s.pre, static_cast<size_t>(R) * H);
  float* mproj = ensure(s.mproj, static_cast<size_t>(S) * H);
  float* agg_buf = ensure(s.agg, 2 * static_cast<size_t>(H));
  const float ninf = -std::numeric_limits<float>::infinity();

  for (int k = 0; k < K; ++k) {
    // messages of this layer: layer 0 reuses the per-edge messages
    if (k > 0) mlp_rows(model.fx[k], rows, R, tmp, msg);
    // per-type max into the ego, zero for a missing type, then the max over types
    for (int g = 0; g < S; ++g) {
      float* agg_a = agg_buf;
      float* agg_o = agg_buf + H;
      std::fill(agg_buf, agg_buf + 2 * H, ninf);
      bool has_a = false, has_o = false;
      for (int r = sg.offset[g]; r < sg.offset[g + 1]; ++r) {
        const int e = sg.edge[r];
        const float* src =
            k == 0 ? msg0 + static_cast<size_t>(e) * H : msg + static_cast<size_t>(r) * H;
        float* dst = type[e] == kAgentEdge ? agg_a : agg_o;
        (type[e] == kAgentEdge ? has_a : has_o) = true;
        for (int j = 0; j < H; ++j) dst[j] = std::max(dst[j], src[j]);
      }
      if (!has_a) std::fill(agg_a, agg_a + H, 0.0f);
      if (!has_o) std::fill(agg_o, agg_o + H, 0.0f);
      float* mg = h_out + static_cast<size_t>(g) * H;
      for (int j = 0; j < H; ++j) mg[j] += std::max(agg_a[j], agg_o[j]);
    }
    // the edge update after the last layer does not reach the output
    if (k == K - 1) break;
    const Linear& l0 = model.edge_mlp[k].l0;
    MapR mp(mproj, S, H);
    mp.noalias() = m * model.edge_wm_t[k];
    mp.rowwise() += l0.b.transpose();
    if (k == 0) {
      for (int g = 0; g < S; ++g) {
        for (int r = sg.offset[g]; r < sg.offset[g + 1]; ++r) {
          const size_t e = sg.edge[r];
          std::memcpy(rows + static_cast<size_t>(r) * H, n0 + e * H, sizeof(float) * H);
          std::memcpy(pre + static_cast<size_t>(r) * H, pre0 + e * H, sizeof(float) * H);
        }
      }
    } else {
      MapR(pre, R, H).noalias() = MapCR(rows, R, H) * model.edge_wn_t[k];
    }
    for (int g = 0; g < S; ++g) {
      const float* mg = mproj + static_cast<size_t>(g) * H;
      for (int r = sg.offset[g]; r < sg.offset[g + 1]; ++r) {
        float* p = pre + static_cast<size_t>(r) * H;
        for (int j = 0; j < H; ++j) p[j] = std::max(p[j] + mg[j], 0.0f);
      }
    }
    linear_rows(model.edge_mlp[k].l2, pre, R, tmp);
    MapR(rows, R, H) += MapCR(tmp, R, H);
  }
}

double encoder_flops(const CamModel& m, int n_edges, const Subgraphs& sg) {
  const double H = m.hidden, E = m.edge_dim, K = m.layers;
  const double n = n_edges, S = sg.count, R = sg.offset[sg.count];
  if (n == 0 || R == 0) return 0.0;
  const double hh = 2.0 * H * H;
  double f = n * (2.0 * E * H + hh) + n * 2.0 * hh;  // edge embedding, layer-0 messages
  if (K > 1) f += n * hh;                            // n-part of edge update 0
  for (int k = 0; k < K - 1; ++k) {
    f += S * hh + R * hh;    // m-part and second layer of the edge update
    if (k > 0) f += R * hh;  // n-part of the edge update
    f += R * 2.0 * hh;       // messages of layer k + 1
  }
  return f;
}

void project_head(const CamModel& model, const float* h, int n_sub, float* z) {
  MapR out(z, n_sub, model.hidden);
  out.noalias() = MapCR(h, n_sub, model.hidden) * model.field_wh_t;
  out.rowwise() += model.field.l0.b.transpose();
}

void subgraphs_phi(const CamModel& model, const float* feature, const uint8_t* type, int n_edges,
                   const Subgraphs& sg, const float* actions, int n, PhiScratch& s, float* out) {
  const int H = model.hidden, A = model.action_dim, S = sg.count;
  s.h.resize(static_cast<size_t>(S) * H);
  s.z.resize(static_cast<size_t>(S) * H);
  s.at.resize(static_cast<size_t>(A) * kScoreBlock);
  s.u.resize(static_cast<size_t>(H) * kScoreBlock);
  s.phi.resize(kScoreBlock);
  encode_subgraphs(model, feature, type, n_edges, sg, s.encoder, s.h.data());
  project_head(model, s.h.data(), S, s.z.data());
  for (int j0 = 0; j0 < n; j0 += kScoreBlock) {
    const int m = std::min(kScoreBlock, n - j0);
    // the block's actions transposed, candidate-minor
    std::fill(s.at.begin(), s.at.end(), 0.0f);
    for (int j = 0; j < m; ++j)
      for (int a = 0; a < A; ++a)
        s.at[static_cast<size_t>(a) * kScoreBlock + j] =
            actions[static_cast<size_t>(j0 + j) * A + a];
    project_actions(model.field_wa.data(), H, A, s.at.data(), m, s.u.data());
    for (int k = 0; k < S; ++k) {
      score_block(s.z.data() + static_cast<size_t>(k) * H, s.u.data(), model.field_w2.data(),
                  model.field_b2, H, m, s.phi.data());
      for (int j = 0; j < m; ++j) out[j0 + j] = k == 0 ? s.phi[j] : std::min(out[j0 + j], s.phi[j]);
    }
  }
}

namespace {

// plain y = W x + b with double accumulation
std::vector<float> ref_linear(const Linear& l, const std::vector<float>& x) {
  std::vector<float> y(l.out());
  for (int o = 0; o < l.out(); ++o) {
    double v = l.b[o];
    for (int i = 0; i < l.in(); ++i) v += static_cast<double>(l.w(o, i)) * x[i];
    y[o] = static_cast<float>(v);
  }
  return y;
}

std::vector<float> ref_mlp(const Mlp2& m, const std::vector<float>& x) {
  auto z = ref_linear(m.l0, x);
  for (float& v : z) v = std::max(v, 0.0f);
  return ref_linear(m.l2, z);
}

}  // namespace

std::vector<float> encode_reference(const CamModel& model, const float* feature,
                                    const uint8_t* type, const int* edges, int n) {
  const int H = model.hidden, E = model.edge_dim;
  std::vector<float> m = ref_mlp(model.embed, {1.0f, 0.0f, 0.0f});
  std::vector<std::vector<float>> state(n);
  for (int i = 0; i < n; ++i) {
    const float* f = feature + static_cast<size_t>(edges[i]) * E;
    state[i] = ref_mlp(model.edge_embed, std::vector<float>(f, f + E));
  }
  for (int k = 0; k < model.layers; ++k) {
    std::vector<float> agg[2] = {std::vector<float>(H, 0.0f), std::vector<float>(H, 0.0f)};
    bool seen[2] = {false, false};
    for (int i = 0; i < n; ++i) {
      const int t = type[edges[i]] == kAgentEdge ? 0 : 1;
      auto msg = ref_mlp(model.fx[k], state[i]);
      for (int j = 0; j < H; ++j) agg[t][j] = seen[t] ? std::max(agg[t][j], msg[j]) : msg[j];
      seen[t] = true;
    }
    for (int j = 0; j < H; ++j) m[j] += std::max(agg[0][j], agg[1][j]);
    for (int i = 0; i < n; ++i) {
      std::vector<float> cat = state[i];
      cat.insert(cat.end(), m.begin(), m.end());
      auto upd = ref_mlp(model.edge_mlp[k], cat);
      for (int j = 0; j < H; ++j) state[i][j] += upd[j];
    }
  }
  return m;
}

float phi_reference(const CamModel& model, const std::vector<float>& h, const float* action) {
  std::vector<float> x = h;
  x.insert(x.end(), action, action + model.action_dim);
  return ref_mlp(model.field, x)[0];
}

}  // namespace camx
