#include "core/nn/baseline_net.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/graph.h"
#include "core/base/rng.h"
#include "envs/registry.h"

namespace camx {

namespace {

// graphs of one agent each: a goal edge always (as the baselines build them), and none, some or
// both of the other types; E features per edge, A actions per graph
GraphBatch make_goal_batch(int E, int A, uint64_t seed) {
  const int counts[][2] = {{0, 0}, {2, 0}, {0, 3}, {2, 4}, {1, 1}};
  Stream rng(seed, 0, 0, 0, StreamPurpose::kTrain);
  GraphBatch b;
  b.edge_dim = E;
  b.action_dim = A;
  b.offset = {0};
  for (const auto& c : counts) {
    auto edge = [&](EdgeType t) {
      b.type.push_back(t);
      for (int j = 0; j < E; ++j) b.feature.push_back(rng.uniform(-1.5f, 1.5f));
    };
    edge(kGoalEdge);
    for (int i = 0; i < c[0]; ++i) edge(kAgentEdge);
    for (int i = 0; i < c[1]; ++i) edge(kObstacleEdge);
    b.offset.push_back(static_cast<int>(b.type.size()));
    for (int a = 0; a < A; ++a) b.action.push_back(rng.uniform(-1.0f, 1.0f));
    ++b.n_graphs;
  }
  return b;
}

// L = sum c .* y with fixed weights c
MatT<double> weights_like(int rows, int cols) {
  MatT<double> c(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) c(i, j) = 0.3 + 0.7 * std::sin(1.0 + 3 * i + j);
  }
  return c;
}

double loss(const RlNetParams<double>& p, const GraphBatch& b, const MatT<double>& c) {
  return (rl_forward(p, b).array() * c.array()).sum();
}

// central differences of L against every value of `values` (pointers into p's or b's storage)
template <class Eval>
void expect_matches_fd(const std::vector<double>& analytic, const std::vector<double*>& values,
                       Eval&& eval, const char* what) {
  ASSERT_EQ(analytic.size(), values.size());
  const double eps = 1e-6;
  int nonzero = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const double keep = *values[i];
    *values[i] = keep + eps;
    const double lp = eval();
    *values[i] = keep - eps;
    const double lm = eval();
    *values[i] = keep;
    const double fd = (lp - lm) / (2 * eps);
    ASSERT_NEAR(analytic[i], fd, 1e-6 + 1e-5 * std::abs(fd)) << what << " " << i;
    nonzero += std::abs(fd) > 1e-8;
  }
  EXPECT_GT(nonzero, static_cast<int>(values.size()) / 3) << what;
}

}  // namespace

// every parameter of the critic (head on [h, a], and on [h, max of h over the graph's state,
// a]), of a squashed actor (head on h, tanh) and of a barrier
TEST(RlNet, ParameterGradientsMatchFiniteDifferences) {
  struct Case {
    int action_in, out;
    bool squash, pool;
  };
  for (const Case c : {Case{2, 1, false, false}, Case{2, 1, false, true}, Case{0, 2, true, false},
                       Case{0, 1, false, false}}) {
    const RlNetParams<double> p =
        cast_rl_net<double>(make_random_rl_net(6, 3, 9, c.action_in, c.out, c.squash, 4, c.pool));
    GraphBatch b = make_goal_batch(9, 2, 5);
    b.group = {0, 2, 5};  // two states of 2 and 3 agents
    const MatT<double> w = weights_like(b.n_graphs, c.out);
    RlNetParams<double> grad = p.zeros_like();
    rl_backward(p, rl_record(p, b), w, grad);
    std::vector<double> analytic;
    grad.for_each(
        [&](const auto& a) { analytic.insert(analytic.end(), a.data(), a.data() + a.size()); });
    RlNetParams<double> q = p;
    std::vector<double*> values;
    q.for_each([&](auto& a) {
      for (Eigen::Index i = 0; i < a.size(); ++i) values.push_back(a.data() + i);
    });
    ASSERT_EQ(static_cast<int64_t>(values.size()), p.size());
    expect_matches_fd(
        analytic, values, [&] { return loss(q, b, w); }, "parameter");
  }
}

// the critic's action input (the actor's loss -Q(x, pi(x)) flows through it) and the edge
// features (MACBF's h(x') flows through the next state's edges)
TEST(RlNet, ActionAndFeatureGradientsMatchFiniteDifferences) {
  for (bool pool : {false, true}) {
    const RlNetParams<double> p =
        cast_rl_net<double>(make_random_rl_net(6, 3, 9, 2, 1, false, 6, pool));
    GraphBatch b = make_goal_batch(9, 2, 7);
    b.group = {0, 3, 5};
    const MatT<double> w = weights_like(b.n_graphs, 1);
    RlNetParams<double> grad = p.zeros_like();
    MatT<double> da, dx;
    rl_backward(p, rl_record(p, b), w, grad, &da, &dx);
    ASSERT_EQ(da.rows(), b.n_graphs);
    ASSERT_EQ(dx.rows(), b.offset[b.n_graphs]);
    // the batch holds floats: difference a double copy of the inputs
    std::vector<double> actions(b.action.begin(), b.action.end()),
        features(b.feature.begin(), b.feature.end());
    auto eval = [&] {
      GraphBatch c = b;
      for (size_t i = 0; i < actions.size(); ++i) c.action[i] = static_cast<float>(actions[i]);
      for (size_t i = 0; i < features.size(); ++i) c.feature[i] = static_cast<float>(features[i]);
      return loss(p, c, w);
    };
    // float inputs limit the step: compare with a looser tolerance through a coarse step
    auto check = [&](std::vector<double>& v, const MatT<double>& analytic, const char* what) {
      const double eps = 1e-3;
      int nonzero = 0;
      for (size_t i = 0; i < v.size(); ++i) {
        const double keep = v[i];
        v[i] = keep + eps;
        const double lp = eval();
        v[i] = keep - eps;
        const double lm = eval();
        v[i] = keep;
        const double fd = (lp - lm) / (2 * eps);
        ASSERT_NEAR(analytic.data()[i], fd, 1e-4 + 1e-3 * std::abs(fd)) << what << " " << i;
        nonzero += std::abs(fd) > 1e-6;
      }
      EXPECT_GT(nonzero, static_cast<int>(v.size()) / 3) << what;
    };
    check(actions, da, "action");
    check(features, dx, "feature");
  }
}

// without a parameter gradient (the trainers' passes that want only d/d input) the input
// gradients are the same numbers, and nothing else is computed
TEST(RlNet, InputGradientsAloneEqualThoseBesideTheParameters) {
  for (bool pool : {false, true}) {
    const RlNetParams<float> p = make_random_rl_net(6, 3, 9, 2, 1, false, 6, pool);
    GraphBatch b = make_goal_batch(9, 2, 7);
    b.group = {0, 3, 5};
    const MatT<float> w = weights_like(b.n_graphs, 1).cast<float>();
    const RlTape<float> tape = rl_record(p, b);
    RlNetParams<float> grad = p.zeros_like();
    MatT<float> da, dx, da_alone, dx_alone, da_head;
    rl_backward(p, tape, w, grad, &da, &dx);
    rl_backward(p, tape, w, static_cast<RlNetParams<float>*>(nullptr), &da_alone, &dx_alone);
    rl_backward(p, tape, w, static_cast<RlNetParams<float>*>(nullptr), &da_head);
    ASSERT_GT(da.cwiseAbs().maxCoeff(), 0.0f);
    ASSERT_GT(dx.cwiseAbs().maxCoeff(), 0.0f);
    EXPECT_EQ(da, da_alone);
    EXPECT_EQ(dx, dx_alone);
    EXPECT_EQ(da, da_head);
  }
}

// the pooled critic reads its state's other agents and nothing of other states
TEST(RlNet, ThePooledCriticSeesItsOwnStateOnly) {
  const RlNetParams<float> p = make_random_rl_net(8, 2, 9, 2, 1, false, 3, true);
  GraphBatch b = make_goal_batch(9, 2, 13);
  b.group = {0, 2, 5};
  const MatT<float> y = rl_forward(p, b);
  GraphBatch c = b;
  for (int e = c.offset[4]; e < c.offset[5]; ++e) c.feature[static_cast<size_t>(e) * 9] += 0.7f;
  const MatT<float> z = rl_forward(p, c);
  EXPECT_EQ(z(0, 0), y(0, 0));
  EXPECT_EQ(z(1, 0), y(1, 0));
  EXPECT_NE(z(2, 0), y(2, 0));  // graph 4 shares the state of graphs 2 and 3
  EXPECT_NE(z(4, 0), y(4, 0));
}

// the goal edge is aggregated as a type of its own (per-type max, then the max over types):
// relabelling it as an obstacle edge changes the outputs of graphs that also hold obstacles, and
// not those of a graph of the goal edge alone (one type present either way)
TEST(RlNet, TheGoalEdgeIsAThirdTypeOfTheBody) {
  const RlNetParams<float> p = make_random_rl_net(8, 3, 9, 0, 2, true, 9);
  GraphBatch b = make_goal_batch(9, 0, 11);
  const MatT<float> y = rl_forward(p, b);
  ASSERT_EQ(y.rows(), b.n_graphs);
  EXPECT_LE(y.cwiseAbs().maxCoeff(), 1.0f) << "tanh bounds the actor";
  // relabel every goal edge as an obstacle edge: the outputs change
  GraphBatch c = b;
  for (auto& t : c.type) {
    if (t == kGoalEdge) t = kObstacleEdge;
  }
  const MatT<float> z = rl_forward(p, c);
  EXPECT_GT((y - z).cwiseAbs().maxCoeff(), 1e-4f);
  // graph 0 holds the goal edge only: as one type among three missing ones, the same as one
  // obstacle edge alone under the obstacle type
  EXPECT_NEAR(y(0, 0), z(0, 0), 1e-6f);
  EXPECT_NEAR(y(0, 1), z(0, 1), 1e-6f);
}

// each swarm env appends one goal edge per agent: [0, 0, 1, own features, goal - position
// clipped to +-6], zero-padded; the other edges are kept as they were
TEST(RlNet, GoalEdgesFollowTheEdgeLayoutOfEachEnv) {
  struct Case {
    const char* env;
    int own;  // the own-feature count in the layout
  };
  for (const Case c : {Case{"car", 2}, Case{"dubins", 3}, Case{"drone", 7}}) {
    const Env* env = find_env(c.env);
    ASSERT_NE(env, nullptr) << c.env;
    const EnvSpec& spec = env->spec();
    auto params = env->setting_params("mixed", 8, -1);
    ASSERT_TRUE(params.ok());
    auto ep = env->make_scene(*params, 3);
    ASSERT_TRUE(ep.ok());
    ep->goal[0] = ep->var(0)[0] + 40.0f;  // agent 0's goal far along x: clipped
    SwarmGraph g, with_goals;
    EnvScratch scratch;
    env->build_graph(*ep, g, scratch);
    ASSERT_TRUE(add_goal_edges(*env, *ep, g, with_goals));
    ASSERT_EQ(with_goals.n_edges, g.n_edges + ep->n_agents);
    const int E = spec.edge_dim;
    for (int i = 0; i < ep->n_agents; ++i) {
      const int lo = with_goals.offset[i], last = with_goals.offset[i + 1] - 1;
      ASSERT_EQ(last - lo, g.edges_of(i)) << c.env;
      for (int e = 0; e < g.edges_of(i); ++e) {
        ASSERT_EQ(with_goals.type[lo + e], g.type[g.offset[i] + e]);
        for (int k = 0; k < E; ++k) {
          ASSERT_EQ(with_goals.feature[static_cast<size_t>(lo + e) * E + k],
                    g.feature[static_cast<size_t>(g.offset[i] + e) * E + k]);
        }
      }
      ASSERT_EQ(with_goals.type[last], kGoalEdge);
      const float* f = with_goals.feature.data() + static_cast<size_t>(last) * E;
      EXPECT_EQ(f[0], 0.0f);
      EXPECT_EQ(f[1], 0.0f);
      EXPECT_EQ(f[2], 1.0f);
      for (int d = 0; d < spec.pos_dim; ++d) {
        const float want = std::clamp(ep->goal_dim(d)[i] - ep->var(d)[i], -6.0f, 6.0f);
        EXPECT_FLOAT_EQ(f[3 + c.own + d], want) << c.env << " agent " << i << " axis " << d;
      }
      for (int k = 3 + c.own + spec.pos_dim; k < E; ++k) EXPECT_EQ(f[k], 0.0f) << c.env;
    }
    EXPECT_FLOAT_EQ(
        with_goals.feature[static_cast<size_t>(with_goals.offset[1] - 1) * E + 3 + c.own], 6.0f);
    // the own features are the ones the agent's obstacle edges carry (car, dubins: right after
    // the type)
    if (std::string(c.env) != "drone") {
      for (int i = 0; i < ep->n_agents; ++i) {
        for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) {
          if (g.type[e] != kObstacleEdge) continue;
          const float* goal =
              with_goals.feature.data() + static_cast<size_t>(with_goals.offset[i + 1] - 1) * E;
          for (int k = 0; k < c.own; ++k)
            EXPECT_EQ(goal[3 + k], g.feature[static_cast<size_t>(e) * E + 3 + k]);
        }
      }
    }
  }
  // ur5 has none
  const Env* arms = find_env("ur5");
  ASSERT_NE(arms, nullptr);
  Episode empty;
  float out[32];
  EXPECT_FALSE(arms->goal_edge(empty, 0, out));
}

}  // namespace camx
