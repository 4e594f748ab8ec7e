#include "core/policy/landscape.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/rng.h"
#include "core/nn/cam_forward.h"
#include "envs/car.h"
#include "envs/dubins.h"

namespace camx {

namespace {

// the plain reference: the agent's graph at the moved state, the policy's decomposition,
// encode_reference per subgraph, phi_reference composed by min
float reference_phi(const Env& env, const CamModel& m, Episode ep, int agent, float action,
                    float dtheta, uint64_t seed, int step) {
  ep.var(CarEnv::kTheta)[agent] += dtheta;
  SwarmGraph g;
  EnvScratch scratch;
  env.build_graph(ep, g, scratch);
  const int off = g.offset[agent], n = g.edges_of(agent);
  Subgraphs subs;
  std::vector<int> tmp;
  Stream rng(seed, 0, agent, step, StreamPurpose::kDecompose);
  decompose_random(g.type.data() + off, n, DecomposeLimits{}, rng, subs, tmp);
  float phi = INFINITY;
  for (int s = 0; s < subs.count; ++s) {
    const auto h =
        encode_reference(m, g.feature.data() + static_cast<size_t>(off) * g.edge_dim,
                         g.type.data() + off, subs.edge.data() + subs.offset[s], subs.size(s));
    phi = std::min(phi, phi_reference(m, h, &action));
  }
  return phi;
}

Episode crowded_scene() {
  // agent 0 among three agents and five obstacles within its radius
  return CarEnv::make_episode({2.0f, 2.6f, 1.5f, 2.4f}, {2.0f, 2.3f, 2.8f, 1.2f},
                              {0.3f, -2.0f, 1.0f, 2.5f}, {1.2f, 2.9f, 2.0f, 1.4f, 2.6f},
                              {1.6f, 1.9f, 3.0f, 2.4f, 1.5f}, 5.0f, 1.5f);
}

}  // namespace

TEST(Landscape, EveryCellEqualsThePlainReferenceOverTheSameSubgraphs) {
  CarEnv car;
  const CamModel m = make_random_cam_model(16, 2, 9, 1, 5);
  const Episode ep = crowded_scene();
  LandscapeSpec spec;
  spec.agent = 0;
  spec.nx = 13;
  spec.ny = 9;
  spec.x = {true, 0, -1.0f, 1.0f, "turn"};
  spec.y = {false, CarEnv::kTheta, -3.0f, 3.0f, "theta"};
  spec.action = {0.0f};
  spec.case_seed = 7;
  spec.step = 3;
  auto L = cam_landscape(car, m, ep, spec);
  ASSERT_TRUE(L.ok()) << L.error().message;
  EXPECT_GT(L->subgraphs, 1);  // the decomposition really splits this graph
  EXPECT_EQ(L->edges, 8);
  double worst = 0;
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) {
      const float ref = reference_phi(car, m, ep, 0, L->xs[i], L->ys[j], 7, 3);
      worst = std::max(
          worst, std::abs(static_cast<double>(L->phi[static_cast<size_t>(j) * spec.nx + i]) - ref));
    }
  EXPECT_LT(worst, 1e-4);
  EXPECT_FLOAT_EQ(L->xs.front(), -1.0f);
  EXPECT_FLOAT_EQ(L->ys.back(), 3.0f);
  // the landscape is not flat: the grid really varies phi
  EXPECT_GT(L->max - L->min, 1e-3f);
}

TEST(Landscape, BadAxesAndAgentsAreRefusedByName) {
  CarEnv car;
  const CamModel m = make_random_cam_model(8, 1, 9, 1, 2);
  const Episode ep = crowded_scene();
  LandscapeSpec spec;
  spec.x = {true, 0, -1, 1, "turn"};
  spec.y = {true, 1, -1, 1, "a1"};
  spec.action = {0.0f};
  auto r = cam_landscape(car, m, ep, spec);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("axis 'a1' is not an action dimension of env 'car'"),
            std::string::npos)
      << r.error().message;
  spec.y = {false, CarEnv::kTheta, -1, 1, "theta"};
  spec.agent = 9;
  r = cam_landscape(car, m, ep, spec);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("agent 9 is not in the scene"), std::string::npos);
  spec.agent = 0;
  spec.y = spec.x;
  r = cam_landscape(car, m, ep, spec);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("the same"), std::string::npos);
}

}  // namespace camx

namespace camx {

TEST(Landscape, TwoActionDimensionsMatchThePlainReference) {
  DubinsEnv env;
  const CamModel m = make_random_cam_model(16, 2, 11, 2, 9);
  const Episode ep =
      DubinsEnv::make_episode({2.0f, 2.6f, 1.5f}, {2.0f, 2.3f, 2.8f}, {0.5f, 0.2f, 0.9f},
                              {0.3f, -2.0f, 1.0f}, {1.2f, 2.9f}, {1.6f, 1.9f}, 5.0f, 1.5f);
  LandscapeSpec spec;
  spec.nx = 7;
  spec.ny = 5;
  spec.x = {true, 0, -1.0f, 1.0f, "accel"};
  spec.y = {true, 1, -1.0f, 1.0f, "turn"};
  spec.action = {0.0f, 0.0f};
  spec.decompose = false;
  auto L = cam_landscape(env, m, ep, spec);
  ASSERT_TRUE(L.ok()) << L.error().message;
  SwarmGraph g;
  EnvScratch scratch;
  env.build_graph(ep, g, scratch);
  std::vector<int> all(g.edges_of(0));
  for (int k = 0; k < g.edges_of(0); ++k) all[k] = k;
  const auto h = encode_reference(m, g.feature.data(), g.type.data(), all.data(), g.edges_of(0));
  double worst = 0;
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) {
      const float a[2] = {L->xs[i], L->ys[j]};
      worst = std::max(worst,
                       std::abs(static_cast<double>(L->phi[static_cast<size_t>(j) * spec.nx + i]) -
                                phi_reference(m, h, a)));
    }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(L->max - L->min, 1e-3f);
}

}  // namespace camx
