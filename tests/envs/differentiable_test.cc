// The learned baselines' differentiable pieces of each swarm env: the one-agent step and the
// edge features as functions of explicit states, with their Jacobians checked against central
// finite differences, and the values against what step, build_graph and goal_edge produce.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "core/base/rng.h"
#include "envs/registry.h"

namespace camx {

namespace {

// a state away from every clip: small speeds and angles, positions in the map
std::vector<float> random_state(const EnvSpec& spec, Stream& rng) {
  std::vector<float> s(spec.state_dim);
  for (int v = 0; v < spec.state_dim; ++v) s[v] = rng.uniform(-0.6f, 0.6f);
  for (int d = 0; d < spec.pos_dim; ++d) s[d] = rng.uniform(0.5f, 2.5f);
  if (spec.name == "dubins") s[2] = rng.uniform(0.2f, 0.8f);  // speed inside (0, 1)
  return s;
}

// central differences of f: R^n -> R^m at x, as an (m x n) row-major matrix
template <class F>
std::vector<double> numeric_jacobian(F&& f, std::vector<float> x, int m) {
  const int n = static_cast<int>(x.size());
  std::vector<double> jac(static_cast<size_t>(m) * n);
  std::vector<float> hi(m), lo(m);
  const float eps = 1e-3f;
  for (int c = 0; c < n; ++c) {
    const float keep = x[c];
    x[c] = keep + eps;
    f(x.data(), hi.data());
    x[c] = keep - eps;
    f(x.data(), lo.data());
    x[c] = keep;
    for (int r = 0; r < m; ++r) jac[static_cast<size_t>(r) * n + c] = (hi[r] - lo[r]) / (2.0 * eps);
  }
  return jac;
}

void expect_close(const std::vector<float>& analytic, const std::vector<double>& numeric,
                  const std::string& what) {
  ASSERT_EQ(analytic.size(), numeric.size()) << what;
  int nonzero = 0;
  for (size_t i = 0; i < analytic.size(); ++i) {
    ASSERT_NEAR(analytic[i], numeric[i], 2e-3 + 2e-3 * std::abs(numeric[i]))
        << what << " entry " << i;
    nonzero += std::abs(numeric[i]) > 1e-4;
  }
  EXPECT_GT(nonzero, 0) << what;
}

const char* const kEnvs[] = {"car", "dubins", "drone"};

}  // namespace

TEST(Differentiable, StepJacobiansMatchFiniteDifferencesAndTheStep) {
  for (const char* name : kEnvs) {
    const Env& env = *find_env(name);
    const EnvSpec& spec = env.spec();
    const int S = spec.state_dim, A = spec.action_dim;
    Stream rng(5, 0, 0, 0, StreamPurpose::kTrain);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<float> s = random_state(spec, rng);
      std::vector<float> a(A);
      for (float& v : a) v = rng.uniform(-0.9f, 0.9f);
      std::vector<float> next(S), jac(static_cast<size_t>(S) * A);
      ASSERT_TRUE(env.step_agent(s.data(), a.data(), next.data(), jac.data())) << name;
      auto f = [&](const float* action, float* out) {
        env.step_agent(s.data(), action, out, nullptr);
      };
      expect_close(jac, numeric_jacobian(f, a, S), std::string(name) + " step");
      // the same next state as the episode's step (up to the compiler's contraction of a * b + c
      // into one rounding, which may differ between the two call sites)
      auto params = env.setting_params("mixed", 1, -1);
      auto ep = env.make_scene(*params, 0);
      ASSERT_TRUE(ep.ok());
      for (int v = 0; v < S; ++v) ep->var(v)[0] = s[v];
      env.step(*ep, a.data());
      for (int v = 0; v < S; ++v)
        ASSERT_NEAR(ep->var(v)[0], next[v], 1e-6f) << name << " variable " << v;
    }
  }
  // a clipped action moves nothing through its column
  const Env& car = *find_env("car");
  const float s[3] = {1, 1, 0.3f}, a[1] = {1.5f};
  float next[3], jac[3];
  car.step_agent(s, a, next, jac);
  for (float j : jac) EXPECT_EQ(j, 0.0f);
}

TEST(Differentiable, EdgeFeatureJacobiansMatchFiniteDifferences) {
  for (const char* name : kEnvs) {
    const Env& env = *find_env(name);
    const EnvSpec& spec = env.spec();
    const int S = spec.state_dim, E = spec.edge_dim;
    Stream rng(6, 0, 0, 0, StreamPurpose::kTrain);
    for (int trial = 0; trial < 10; ++trial) {
      const std::vector<float> r = random_state(spec, rng), s = random_state(spec, rng);
      const std::vector<float> o = {rng.uniform(0.0f, 3.0f), rng.uniform(0.0f, 3.0f)};
      std::vector<float> g(spec.pos_dim);
      for (float& v : g) v = rng.uniform(0.0f, 3.0f);
      for (const EdgeType type : {kAgentEdge, kObstacleEdge, kGoalEdge}) {
        const std::vector<float>& sender = type == kAgentEdge ? s : (type == kObstacleEdge ? o : g);
        std::vector<float> out(E), dr(static_cast<size_t>(E) * S), ds(static_cast<size_t>(E) * S);
        ASSERT_TRUE(env.edge_features(type, r.data(), sender.data(), out.data(), dr.data(),
                                      type == kAgentEdge ? ds.data() : nullptr));
        EXPECT_EQ(out[type], 1.0f);
        const std::string what = std::string(name) + " edge type " + std::to_string(type);
        auto by_receiver = [&](const float* x, float* f) {
          env.edge_features(type, x, sender.data(), f, nullptr, nullptr);
        };
        expect_close(dr, numeric_jacobian(by_receiver, r, E), what + " d/receiver");
        if (type == kAgentEdge) {
          auto by_sender = [&](const float* x, float* f) {
            env.edge_features(type, r.data(), x, f, nullptr, nullptr);
          };
          expect_close(ds, numeric_jacobian(by_sender, s, E), what + " d/sender");
        }
      }
    }
  }
}

// the features of build_graph's and goal_edge's edges are edge_features of the states
TEST(Differentiable, EdgeFeaturesAreTheGraphsEdges) {
  for (const char* name : kEnvs) {
    const Env& env = *find_env(name);
    const EnvSpec& spec = env.spec();
    const int S = spec.state_dim, E = spec.edge_dim;
    auto params = env.setting_params("chase", 16, -1);
    auto ep = env.make_scene(*params, 2);
    ASSERT_TRUE(ep.ok());
    SwarmGraph g;
    EnvScratch scratch;
    env.build_graph(*ep, g, scratch);
    auto state = [&](int i) {
      std::vector<float> s(S);
      for (int v = 0; v < S; ++v) s[v] = ep->var(v)[i];
      return s;
    };
    int checked[2] = {0, 0};
    std::vector<float> f(E);
    for (int i = 0; i < ep->n_agents; ++i) {
      const std::vector<float> r = state(i);
      for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
        const int j = g.source[e];
        std::vector<float> sender =
            g.type[e] == kAgentEdge ? state(j)
                                    : std::vector<float>{ep->obstacle_x()[j], ep->obstacle_y()[j]};
        env.edge_features(static_cast<EdgeType>(g.type[e]), r.data(), sender.data(), f.data(),
                          nullptr, nullptr);
        for (int k = 0; k < E; ++k)
          ASSERT_EQ(f[k], g.feature[static_cast<size_t>(e) * E + k]) << name;
        ++checked[g.type[e]];
      }
      std::vector<float> goal(E), want(E), gpos(spec.pos_dim);
      for (int d = 0; d < spec.pos_dim; ++d) gpos[d] = ep->goal_dim(d)[i];
      ASSERT_TRUE(env.goal_edge(*ep, i, goal.data()));
      env.edge_features(kGoalEdge, r.data(), gpos.data(), want.data(), nullptr, nullptr);
      EXPECT_EQ(goal, want) << name;
    }
    EXPECT_GT(checked[0], 0) << name;
    EXPECT_GT(checked[1], 0) << name;
  }
}

}  // namespace camx
