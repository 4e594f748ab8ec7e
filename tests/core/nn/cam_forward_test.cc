#include "core/nn/cam_forward.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/nn/score_kernel.h"
#include "core/policy/decompose.h"
#include "envs/car.h"
#include "test_util.h"

namespace camx {

namespace {

// phi of one agent for one action on the given subgraphs, composed by min, via the fast path
float fast_phi(const CamModel& m, const SwarmGraph& g, int agent, const Subgraphs& sg, float a) {
  EncoderScratch scratch;
  const int off = g.offset[agent];
  std::vector<float> h(static_cast<size_t>(sg.count) * m.hidden), z(h.size());
  std::vector<float> u(static_cast<size_t>(m.hidden) * kScoreBlock);
  encode_subgraphs(m, g.feature.data() + static_cast<size_t>(off) * g.edge_dim, g.type.data() + off,
                   g.edges_of(agent), sg, scratch, h.data());
  project_head(m, h.data(), sg.count, z.data());
  std::vector<float> at(static_cast<size_t>(m.action_dim) * kScoreBlock, 0.0f);
  at[0] = a;
  project_actions(m.field_wa.data(), m.hidden, m.action_dim, at.data(), 1, u.data());
  float phi = 0;
  for (int s = 0; s < sg.count; ++s) {
    float v = 0;
    score_block(z.data() + static_cast<size_t>(s) * m.hidden, u.data(), m.field_w2.data(),
                m.field_b2, m.hidden, 1, &v);
    phi = s == 0 ? v : std::min(phi, v);
  }
  return phi;
}

}  // namespace

TEST(CamNet, ReproducesTheReferenceModelsPhiOnTheGoldenScenes) {
  CAMX_REQUIRE_REFERENCE(model_path, "models/car_v125.safetensors");
  CAMX_REQUIRE_REFERENCE(golden_path, "golden/car_v125_phi.json");
  auto model = load_cam_model(model_path);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const auto golden = nlohmann::json::parse(test::read_text(golden_path));
  const std::vector<float> actions = golden["actions"].get<std::vector<float>>();
  CarEnv car;
  int checked = 0;
  double worst = 0;
  for (const auto& scene : golden["scenes"]) {
    std::vector<float> x, y, th, ox, oy;
    for (const auto& a : scene["agents"]) {
      x.push_back(a[0]);
      y.push_back(a[1]);
      th.push_back(a[2]);
    }
    for (const auto& o : scene["obstacles"]) {
      ox.push_back(o[0]);
      oy.push_back(o[1]);
    }
    Episode ep = CarEnv::make_episode(x, y, th, ox, oy, 0, car.spec().radius);
    SwarmGraph g;
    EnvScratch es;
    car.build_graph(ep, g, es);
    int a2a = 0, o2a = 0;
    for (uint8_t t : g.type) (t == kAgentEdge ? a2a : o2a)++;
    EXPECT_EQ(a2a, scene["a2a_edges"].get<int>()) << scene["name"];
    EXPECT_EQ(o2a, scene["o2a_edges"].get<int>()) << scene["name"];
    for (int i = 0; i < ep.n_agents; ++i) {
      Subgraphs full;
      decompose_none(g.edges_of(i), full);
      for (size_t k = 0; k < actions.size(); ++k) {
        const float want = scene["phi"][i][k].get<float>();
        const float got = fast_phi(*model, g, i, full, actions[k]);
        worst = std::max(worst, static_cast<double>(std::abs(got - want)));
        ASSERT_NEAR(got, want, 2e-5) << scene["name"] << " agent " << i << " action " << k;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 32 * (1 + 3 + 1 + 8 + 8 + 32));
  RecordProperty("max_abs_error", std::to_string(worst));
}

TEST(CamNet, BatchedSubgraphEncoderMatchesThePlainReference) {
  const CamModel m = make_random_cam_model(16, 3, 9, 1, 11);
  Stream rng(99, 0, 0, 0, StreamPurpose::kTrain);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = static_cast<int>(rng.below(14));
    SwarmGraph g;
    g.n_agents = 1;
    g.edge_dim = 9;
    g.offset = {0, n};
    g.n_edges = n;
    for (int e = 0; e < n; ++e) {
      // a mix of types, including graphs of one type only
      const bool agent = trial % 3 == 0 ? true : (trial % 3 == 1 ? false : rng.below(2) == 0);
      g.type.push_back(agent ? kAgentEdge : kObstacleEdge);
      for (int c = 0; c < 9; ++c) g.feature.push_back(rng.uniform(-1.5f, 1.5f));
    }
    Subgraphs sg;
    std::vector<int> scratch;
    if (trial % 4 == 0)
      decompose_none(n, sg);
    else
      decompose_random(g.type.data(), n, DecomposeLimits{}, rng, sg, scratch);
    for (int s = 0; s < sg.count; ++s) {
      // reference: each subgraph on its own, scalar loops
      const auto h = encode_reference(m, g.feature.data(), g.type.data(),
                                      sg.edge.data() + sg.offset[s], sg.size(s));
      Subgraphs one;
      one.clear();
      one.edge.assign(sg.edge.begin() + sg.offset[s], sg.edge.begin() + sg.offset[s + 1]);
      one.offset.push_back(static_cast<int>(one.edge.size()));
      one.count = 1;
      for (float a : {-1.0f, -0.3f, 0.4f, 1.0f}) {
        ASSERT_NEAR(fast_phi(m, g, 0, one, a), phi_reference(m, h, &a), 2e-5);
      }
    }
    // the batched call over all subgraphs equals the min of the per-subgraph references
    for (float a : {-0.7f, 0.2f}) {
      float want = 0;
      for (int s = 0; s < sg.count; ++s) {
        const auto h = encode_reference(m, g.feature.data(), g.type.data(),
                                        sg.edge.data() + sg.offset[s], sg.size(s));
        const float v = phi_reference(m, h, &a);
        want = s == 0 ? v : std::min(want, v);
      }
      ASSERT_NEAR(fast_phi(m, g, 0, sg, a), want, 2e-5);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400);
}

// decompose_random drops a draw equal to an earlier subgraph: scoring the repeats as well
// (anywhere in the batch) gives the same composed phi, up to the GEMM's rounding, which
// depends on the batch's shape whatever it holds
TEST(CamNet, RepeatedSubgraphsChangeNoComposedPhi) {
  const CamModel m = make_random_cam_model(16, 3, 9, 1, 12);
  Stream rng(7, 0, 0, 0, StreamPurpose::kTrain);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 4 + static_cast<int>(rng.below(20));
    SwarmGraph g;
    g.n_agents = 1;
    g.edge_dim = 9;
    g.offset = {0, n};
    g.n_edges = n;
    for (int e = 0; e < n; ++e) {
      g.type.push_back(rng.below(3) == 0 ? kAgentEdge : kObstacleEdge);
      for (int c = 0; c < 9; ++c) g.feature.push_back(rng.uniform(-1.5f, 1.5f));
    }
    Subgraphs sg, with_repeats;
    std::vector<int> scratch;
    decompose_random(g.type.data(), n, DecomposeLimits{}, rng, sg, scratch);
    with_repeats.clear();
    for (int s = sg.count - 1; s >= 0; --s) {  // reversed, every subgraph twice
      for (int copy = 0; copy < 2; ++copy) {
        with_repeats.edge.insert(with_repeats.edge.end(), sg.edge.begin() + sg.offset[s],
                                 sg.edge.begin() + sg.offset[s + 1]);
        with_repeats.offset.push_back(static_cast<int>(with_repeats.edge.size()));
        ++with_repeats.count;
      }
    }
    for (float a : {-0.9f, 0.1f, 0.8f}) {
      ASSERT_NEAR(fast_phi(m, g, 0, sg, a), fast_phi(m, g, 0, with_repeats, a), 1e-6)
          << "trial " << trial;
    }
  }
}

TEST(CamNet, AMissingEdgeTypeAggregatesAsZero) {
  // with only agent edges, m1 = m0 + max(agg_a, 0): a large negative message cannot lower m
  CamModel m = make_random_cam_model(4, 1, 9, 1, 5);
  m.fx[0].l2.w.setZero();
  m.fx[0].l2.b.setConstant(-3.0f);
  m.finalize();
  SwarmGraph g;
  g.n_agents = 1;
  g.edge_dim = 9;
  g.offset = {0, 1};
  g.n_edges = 1;
  g.type = {kAgentEdge};
  g.feature.assign(9, 0.5f);
  Subgraphs full;
  decompose_none(1, full);
  EncoderScratch scratch;
  std::vector<float> h(4);
  encode_subgraphs(m, g.feature.data(), g.type.data(), 1, full, scratch, h.data());
  for (int j = 0; j < 4; ++j) EXPECT_FLOAT_EQ(h[j], m.m0[j]);
  // with both types present the max over types is taken without the zero
  g.offset = {0, 2};
  g.n_edges = 2;
  g.type = {kAgentEdge, kObstacleEdge};
  g.feature.assign(18, 0.5f);
  decompose_none(2, full);
  encode_subgraphs(m, g.feature.data(), g.type.data(), 2, full, scratch, h.data());
  for (int j = 0; j < 4; ++j) EXPECT_FLOAT_EQ(h[j], m.m0[j] - 3.0f);
}

}  // namespace camx
