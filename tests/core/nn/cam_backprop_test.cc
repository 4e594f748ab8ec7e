#include "core/nn/cam_backprop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/rng.h"
#include "core/nn/cam_forward.h"
#include "core/nn/score_kernel.h"
#include "core/policy/decompose.h"

namespace camx {

namespace {

// graphs with no edge, one edge type only, and both types
GraphBatch make_batch(int E, int A, uint64_t seed) {
  const int counts[][2] = {{0, 0}, {2, 0}, {0, 3}, {2, 4}, {1, 1}, {2, 9}};
  Stream rng(seed, 0, 0, 0, StreamPurpose::kTrain);
  GraphBatch b;
  b.edge_dim = E;
  b.action_dim = A;
  b.offset = {0};
  for (const auto& c : counts) {
    for (int t = 0; t < 2; ++t) {
      for (int i = 0; i < c[t]; ++i) {
        b.type.push_back(t == 0 ? kAgentEdge : kObstacleEdge);
        for (int j = 0; j < E; ++j) b.feature.push_back(rng.uniform(-1.5f, 1.5f));
      }
    }
    b.offset.push_back(static_cast<int>(b.type.size()));
    for (int a = 0; a < A; ++a) b.action.push_back(rng.uniform(-1.0f, 1.0f));
    ++b.n_graphs;
  }
  return b;
}

}  // namespace

TEST(CamGrad, TrainingForwardEqualsTheInferenceNetwork) {
  // one action (the car) and several (dynamic Dubins 2, drone 4)
  for (const int A : {1, 2, 4}) {
    const CamModel m = make_random_cam_model(16, 3, 9, A, 21);
    const GraphBatch b = make_batch(9, A, 3);
    const VecT<float> phi = cam_forward(params_of(m), b);
    EncoderScratch scratch;
    for (int g = 0; g < b.n_graphs; ++g) {
      const int off = b.offset[g], n = b.offset[g + 1] - off;
      Subgraphs full;
      decompose_none(n, full);
      std::vector<float> h(16), z(16), u(16 * kScoreBlock),
          at(static_cast<size_t>(A) * kScoreBlock, 0.0f);
      encode_subgraphs(m, b.feature.data() + off * 9, b.type.data() + off, n, full, scratch,
                       h.data());
      project_head(m, h.data(), 1, z.data());
      for (int c = 0; c < A; ++c)
        at[static_cast<size_t>(c) * kScoreBlock] = b.action[static_cast<size_t>(g) * A + c];
      project_actions(m.field_wa.data(), 16, A, at.data(), 1, u.data());
      float want = 0;
      score_block(z.data(), u.data(), m.field_w2.data(), m.field_b2, 16, 1, &want);
      EXPECT_NEAR(phi[g], want, 2e-5) << "graph " << g << ", " << A << " actions";
    }
  }
}

TEST(CamGrad, GradientsMatchFiniteDifferencesInDoublePrecision) {
  const CamParams<double> p = cast_params<double>(params_of(make_random_cam_model(6, 3, 9, 2, 5)));
  const GraphBatch b = make_batch(9, 2, 7);
  VecT<double> c(b.n_graphs);
  for (int g = 0; g < b.n_graphs; ++g) c[g] = 0.3 + 0.7 * std::sin(1.0 + g);  // dL/dphi
  CamParams<double> grad = p.zeros_like();
  cam_backward(p, cam_record(p, b), c, grad);
  // L = sum_g c_g phi_g, central differences on every parameter
  std::vector<double*> params, grads;
  CamParams<double> q = p;
  q.for_each([&](auto& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) params.push_back(a.data() + i);
  });
  grad.for_each([&](auto& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) grads.push_back(a.data() + i);
  });
  ASSERT_EQ(params.size(), grads.size());
  ASSERT_EQ(static_cast<int64_t>(params.size()), p.size());
  const double eps = 1e-6;
  int nonzero = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    const double keep = *params[i];
    *params[i] = keep + eps;
    const double lp = c.dot(cam_forward(q, b));
    *params[i] = keep - eps;
    const double lm = c.dot(cam_forward(q, b));
    *params[i] = keep;
    const double fd = (lp - lm) / (2 * eps);
    ASSERT_NEAR(*grads[i], fd, 1e-6 + 1e-5 * std::abs(fd)) << "parameter " << i;
    nonzero += std::abs(fd) > 1e-8;
  }
  // most parameters take part (dead ReLUs aside)
  EXPECT_GT(nonzero, static_cast<int>(params.size()) / 2);
}

TEST(CamGrad, FloatGradientsAgreeWithDouble) {
  const CamParams<float> pf = params_of(make_random_cam_model(32, 3, 9, 1, 8));
  const CamParams<double> pd = cast_params<double>(pf);
  const GraphBatch b = make_batch(9, 1, 9);
  VecT<float> cf = VecT<float>::Ones(b.n_graphs);
  VecT<double> cd = VecT<double>::Ones(b.n_graphs);
  CamParams<float> gf = pf.zeros_like();
  CamParams<double> gd = pd.zeros_like();
  cam_backward(pf, cam_record(pf, b), cf, gf);
  cam_backward(pd, cam_record(pd, b), cd, gd);
  std::vector<float> a;
  std::vector<double> d;
  gf.for_each([&](const auto& x) { a.insert(a.end(), x.data(), x.data() + x.size()); });
  gd.for_each([&](const auto& x) { d.insert(d.end(), x.data(), x.data() + x.size()); });
  double scale = 0;
  for (double v : d) scale = std::max(scale, std::abs(v));
  for (size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], d[i], 1e-4 * scale) << i;
}

}  // namespace camx
