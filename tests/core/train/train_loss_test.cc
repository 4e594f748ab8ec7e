#include "core/train/train_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/base/graph.h"
#include "core/base/rng.h"
#include "test_util.h"

namespace camx {

namespace {

GraphBatch random_batch(int graphs, uint64_t seed) {
  Stream rng(seed, 0, 0, 0, StreamPurpose::kTrain);
  GraphBatch b;
  b.edge_dim = 9;
  b.action_dim = 1;
  b.offset = {0};
  for (int g = 0; g < graphs; ++g) {
    const int n = static_cast<int>(rng.below(6));
    for (int e = 0; e < n; ++e) {
      b.type.push_back(rng.below(2) ? kAgentEdge : kObstacleEdge);
      for (int j = 0; j < 9; ++j) b.feature.push_back(rng.uniform(-1.5f, 1.5f));
    }
    b.offset.push_back(static_cast<int>(b.type.size()));
    b.action.push_back(rng.uniform(-1.0f, 1.0f));
    ++b.n_graphs;
  }
  return b;
}

LossBatch random_loss_batch(uint64_t seed) {
  LossBatch lb;
  lb.free = random_batch(7, seed);
  lb.danger = random_batch(5, seed + 1);
  lb.pair_now = random_batch(6, seed + 2);
  lb.pair_next = random_batch(6, seed + 3);
  return lb;
}

nlohmann::json to_json(const GraphBatch& b) {
  return {{"offset", b.offset}, {"feature", b.feature}, {"type", b.type}, {"action", b.action}};
}

// the key of each parameter array in the reference layout, in CamParams::for_each order
std::vector<std::string> param_keys(int layers) {
  std::vector<std::string> keys;
  auto mlp = [&](const std::string& p) {
    for (const char* s : {".0.weight", ".0.bias", ".2.weight", ".2.bias"}) keys.push_back(p + s);
  };
  mlp("embed");
  mlp("edge_embed");
  for (int k = 0; k < layers; ++k) {
    mlp("convs." + std::to_string(k) + ".convs.agent__a_near_a__agent.fx");
    mlp("edge_mlps." + std::to_string(k));
  }
  mlp("field");
  return keys;
}

}  // namespace

TEST(TrainLoss, GradientOfTheLossMatchesFiniteDifferences) {
  // thresholds that leave every term partly active on a random network
  LossConfig cfg{0.05f, 0.02f, 0.03f, 0.1f};
  const CamParams<double> p = cast_params<double>(params_of(make_random_cam_model(6, 3, 9, 1, 12)));
  const LossBatch lb = random_loss_batch(40);
  CamParams<double> grad = p.zeros_like();
  const LossTerms t = cam_loss(p, lb, cfg, grad);
  EXPECT_GT(t.free, 0);
  EXPECT_GT(t.danger, 0);
  EXPECT_GT(t.pair, 0);
  CamParams<double> q = p, scratch = p.zeros_like();
  std::vector<double*> params, grads;
  q.for_each([&](auto& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) params.push_back(a.data() + i);
  });
  grad.for_each([&](auto& a) {
    for (Eigen::Index i = 0; i < a.size(); ++i) grads.push_back(a.data() + i);
  });
  const double eps = 1e-6;
  for (size_t i = 0; i < params.size(); i += 3) {
    const double keep = *params[i];
    *params[i] = keep + eps;
    const double lp = cam_loss(q, lb, cfg, scratch).total();
    *params[i] = keep - eps;
    const double lm = cam_loss(q, lb, cfg, scratch).total();
    *params[i] = keep;
    const double fd = (lp - lm) / (2 * eps);
    ASSERT_NEAR(*grads[i], fd, 1e-6 + 1e-5 * std::abs(fd)) << "parameter " << i;
  }
}

TEST(TrainLoss, LossAndGradientsAgreeWithPyTorchAutograd) {
  if (test::run("/usr/bin/python3 -c 'import torch' >/dev/null 2>&1") != 0) {
    GTEST_SKIP()
        << "Debian's python3-torch is not installed (/usr/bin/python3 cannot import torch)";
  }
  const std::string dir = test::temp_dir("torch");
  const CamModel m = make_random_cam_model(16, 3, 9, 1, 31, "car", 0.0f);
  ASSERT_TRUE(write_safetensors(dir + "/m.safetensors", cam_model_to_tensors(m)).ok());
  LossConfig cfg{0.01f, 0.01f, 0.01f, 0.1f};
  const LossBatch lb = random_loss_batch(50);
  nlohmann::json j = {{"free", to_json(lb.free)},
                      {"danger", to_json(lb.danger)},
                      {"pair_now", to_json(lb.pair_now)},
                      {"pair_next", to_json(lb.pair_next)},
                      {"config",
                       {{"g1", cfg.gamma_free},
                        {"g2", cfg.gamma_danger},
                        {"g3", cfg.gamma_pair},
                        {"lambda", cfg.lambda}}}};
  std::ofstream(dir + "/batch.json") << j.dump();
  std::string out;
  ASSERT_EQ(test::run("/usr/bin/python3 " + std::string(CAMX_SOURCE_DIR) +
                          "/scripts/torch_reference.py " + dir + "/m.safetensors " + dir +
                          "/batch.json 2>/dev/null",
                      &out),
            0)
      << out;
  const auto ref = nlohmann::json::parse(out);

  const CamParams<float> p = params_of(m);
  CamParams<float> grad = p.zeros_like();
  const LossTerms t = cam_loss(p, lb, cfg, grad);
  EXPECT_NEAR(t.free, ref["loss"]["free"].get<double>(), 1e-6);
  EXPECT_NEAR(t.danger, ref["loss"]["danger"].get<double>(), 1e-6);
  EXPECT_NEAR(t.pair, ref["loss"]["pair"].get<double>(), 1e-6);
  const auto keys = param_keys(3);
  size_t k = 0;
  int compared = 0;
  grad.for_each([&](const auto& a) {
    const std::vector<double> want = ref["grads"][keys[k]].template get<std::vector<double>>();
    ASSERT_EQ(static_cast<Eigen::Index>(want.size()), a.size()) << keys[k];
    double scale = 0;
    for (double v : want) scale = std::max(scale, std::abs(v));
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a.data()[i], want[i], 1e-4 * scale + 1e-9) << keys[k] << "[" << i << "]";
      ++compared;
    }
    ++k;
  });
  EXPECT_EQ(compared, p.size());
}

TEST(TrainLoss, AdamStepsLikeTorch) {
  // one parameter array of two values, hand-computed torch.optim.Adam steps
  CamParams<float> p = params_of(make_random_cam_model(2, 1, 1, 1, 3));
  CamParams<float> g = p.zeros_like();
  g.field.l2.b[0] = 0.5f;
  const float start = p.field.l2.b[0];
  Adam adam(p, 1e-3, 0.0);
  adam.step(p, g);
  // first step: m_hat = g, v_hat = g^2, update = lr * g / (|g| + eps)
  EXPECT_NEAR(p.field.l2.b[0], start - 1e-3f * 0.5f / (0.5f + 1e-8f), 1e-7);
  adam.step(p, g);
  EXPECT_NEAR(p.field.l2.b[0], start - 2e-3f, 2e-7);
  EXPECT_EQ(adam.steps(), 2);
  // an untouched parameter only decays by the weight decay
  Adam decay(p, 1e-3, 0.1);
  CamParams<float> q = p;
  decay.step(q, p.zeros_like());
  EXPECT_LT(std::abs(q.field.l0.w(0, 0)), std::abs(p.field.l0.w(0, 0)) + 1e-12);
}

// AdamW (GCBF+'s optimiser): the decay lr x wd x p shrinks the weights beside the step, where
// Adam with the decay in its gradient moves a weight without gradient by a whole lr
TEST(TrainLoss, AdamWDecaysTheWeightsBesideTheStep) {
  CamParams<float> p = params_of(make_random_cam_model(2, 1, 1, 1, 3));
  CamParams<float> g = p.zeros_like();
  g.field.l2.b[0] = 0.5f;
  const float b0 = p.field.l2.b[0], w0 = p.field.l0.w(0, 0);
  ASSERT_GT(std::abs(w0), 1e-3f);
  const float lr = 1e-3f, wd = 0.1f;
  CamParams<float> q = p;
  Adam adamw(q, lr, wd);
  adamw.decouple_weight_decay();
  adamw.step(q, g);
  EXPECT_NEAR(q.field.l2.b[0], b0 * (1 - lr * wd) - lr * 0.5f / (0.5f + 1e-8f), 1e-7);
  EXPECT_FLOAT_EQ(q.field.l0.w(0, 0), w0 * (1 - lr * wd));  // no gradient: the decay alone
  CamParams<float> r = p;
  Adam adam(r, lr, wd);
  adam.step(r, g);
  EXPECT_NEAR(std::abs(r.field.l0.w(0, 0)), std::abs(w0) - lr, 1e-6);  // a whole lr towards 0
}

TEST(TrainLoss, GradientClippingAndPlateauSchedule) {
  CamParams<float> g = params_of(make_random_cam_model(4, 1, 9, 1, 2)).zeros_like();
  g.field.l2.b[0] = 3.0f;
  g.embed.l0.b[0] = 4.0f;
  EXPECT_NEAR(clip_grad_norm(g, 1.0), 5.0, 1e-6);
  EXPECT_NEAR(g.field.l2.b[0], 0.6f, 1e-5);
  EXPECT_NEAR(g.embed.l0.b[0], 0.8f, 1e-5);
  EXPECT_NEAR(clip_grad_norm(g, 10.0), 1.0, 1e-5);  // below the bound: unchanged
  EXPECT_NEAR(g.embed.l0.b[0], 0.8f, 1e-5);

  ReduceOnPlateau sched(0.5, 2, 1e-5);
  double lr = 1e-3;
  for (double metric : {1.0, 0.9, 0.95, 0.95}) lr = sched.step(metric, lr);
  EXPECT_DOUBLE_EQ(lr, 1e-3);  // two bad values: patience not yet exceeded
  lr = sched.step(0.95, lr);
  EXPECT_DOUBLE_EQ(lr, 5e-4);
  for (int i = 0; i < 100; ++i) lr = sched.step(1.0, lr);
  EXPECT_DOUBLE_EQ(lr, 1e-5);  // floor
}

}  // namespace camx
