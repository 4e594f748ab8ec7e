#include "core/policy/method.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "core/base/rng.h"
#include "core/io/scenario.h"
#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/greedy.h"
#include "core/policy/macbf.h"
#include "core/policy/nominal.h"
#include "core/policy/orca.h"
#include "core/policy/potential_field.h"
#include "envs/car.h"
#include "envs/drone.h"
#include "envs/dubins.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"
#include "envs/ur5.h"
#include "test_util.h"

namespace camx {

namespace {

// the car with coarsely quantised preference costs, so that many candidates tie
class TiedCar : public CarEnv {
 public:
  void preference(const Episode& ep, int agent, const float* a, int n, float* cost) const override {
    CarEnv::preference(ep, agent, a, n, cost);
    for (int j = 0; j < n; ++j) cost[j] = std::round(cost[j] * 2.0f) / 2.0f;
  }
};

struct Tally {
  int agents = 0, admissible = 0, infeasible = 0;
  int deep = 0;  // admissible choices ranked past the first block of candidates
};

// early exit and full evaluation choose the same candidate for every agent of many scenes,
// along episodes driven by the early-exit choices (steps of them)
Tally compare_early_exit(const Env& env, const CamModel& model, int scenes, int candidates,
                         double density = 3.0, int steps = 1) {
  Tally t;
  PolicyConfig early, full;
  early.candidates = full.candidates = candidates;
  full.early_exit = false;
  PolicyScratch s1, s2;
  for (int k = 0; k < scenes; ++k) {
    SceneParams p;
    p.setting = "custom";
    p.agents = 40;
    p.size = 7;
    p.density = density;
    p.min_dist = 2;
    p.max_dist = 6;
    auto ep = env.make_scene(p, 1000 + k);
    EXPECT_TRUE(ep.ok());
    std::vector<float> actions(ep->n_agents);
    for (int step = 0; step < steps; ++step) {
      SwarmGraph g;
      EnvScratch es;
      env.build_graph(*ep, g, es);
      for (int i = 0; i < ep->n_agents; ++i) {
        float a1 = 0, a2 = 0;
        for (const Method* m : {&cam_method(), &cam_nodecomp_method()}) {
          early.method = full.method = m;
          const ActionChoice c1 = act_agent(env, &model, early, *ep, g, i, k, step, s1, &a1);
          const ActionChoice c2 = act_agent(env, &model, full, *ep, g, i, k, step, s2, &a2);
          EXPECT_EQ(c1.candidate, c2.candidate) << "scene " << k << " agent " << i;
          EXPECT_EQ(c1.admissible, c2.admissible);
          EXPECT_EQ(c1.phi, c2.phi);
          EXPECT_EQ(a1, a2);
          ++t.agents;
          (c1.admissible ? t.admissible : t.infeasible)++;
          if (c1.admissible) {
            int rank = 0;
            for (int j = 0; j < candidates; ++j) {
              rank += s2.cost[j] < s2.cost[c2.candidate] ||
                      (s2.cost[j] == s2.cost[c2.candidate] && j < c2.candidate);
            }
            t.deep += rank >= kScoreBlock;
          }
          if (m == &cam_method()) actions[i] = a1;
        }
      }
      env.step(*ep, actions.data());
    }
  }
  return t;
}

}  // namespace

TEST(Policy, EarlyExitChoosesExactlyWhatFullEvaluationChooses) {
  CarEnv car;
  TiedCar tied;
  // a random model whose threshold leaves a mix of admissible and inadmissible agents
  CamModel m = make_random_cam_model(32, 3, 9, 1, 17);
  {
    PolicyConfig full;
    full.early_exit = false;
    full.candidates = 64;
    SceneParams p{"custom", 40, 7, 3.0, false, -1, 2, 6};
    auto ep = car.make_scene(p, 1);
    SwarmGraph g;
    EnvScratch es;
    car.build_graph(*ep, g, es);
    std::vector<float> phis;
    PolicyScratch s;
    float a;
    // with an unreachable threshold phi is each agent's best composed score
    m.threshold = 1e9f;
    for (int i = 0; i < ep->n_agents; ++i)
      phis.push_back(act_agent(car, &m, full, *ep, g, i, 0, 0, s, &a).phi);
    std::sort(phis.begin(), phis.end());
    m.threshold = phis[phis.size() / 2];
  }
  for (const Env* env : {static_cast<const Env*>(&car), static_cast<const Env*>(&tied)}) {
    const Tally t = compare_early_exit(*env, m, 30, 300);
    EXPECT_EQ(t.agents, 30 * 40 * 2);
    EXPECT_GT(t.admissible, 100);
    EXPECT_GT(t.infeasible, 100);
    EXPECT_GT(t.deep, 20) << "the doubling blocks past the first one are exercised";
  }
}

TEST(Policy, EarlyExitMatchesFullEvaluationWithTheReferenceModel) {
  CAMX_REQUIRE_REFERENCE(path, "models/car_v125.safetensors");
  auto m = load_cam_model(path);
  ASSERT_TRUE(m.ok());
  TiedCar tied;
  CarEnv car;
  Tally t = compare_early_exit(tied, *m, 10, 500);
  EXPECT_EQ(t.agents, 10 * 40 * 2);
  // crowded scenes, where the preferred turns are often refused
  t = compare_early_exit(car, *m, 4, 2000, 3.0, 30);
  EXPECT_EQ(t.agents, 4 * 30 * 40 * 2);
  EXPECT_GT(t.admissible, 0);
  EXPECT_GT(t.deep, 0);
}

namespace {

// the dubins without its preference estimate: every cost exact
class ExactDubins : public DubinsEnv {
 public:
  bool preference_estimate(const Episode&, int, const float*, int, float*, float*) const override {
    return false;
  }
};

// the dubins with coarsely quantised costs (many ties) and its estimate widened to cover them
class TiedDubins : public DubinsEnv {
 public:
  void preference(const Episode& ep, int agent, const float* a, int n, float* cost) const override {
    DubinsEnv::preference(ep, agent, a, n, cost);
    for (int j = 0; j < n; ++j) cost[j] = std::round(cost[j] * 8.0f) / 8.0f;
  }
  bool preference_estimate(const Episode& ep, int agent, const float* a, int n, float* cost,
                           float* err) const override {
    if (!DubinsEnv::preference_estimate(ep, agent, a, n, cost, err)) return false;
    for (int j = 0; j < n; ++j) err[j] += 1.0f / 16.0f;
    return true;
  }
};

class ExactTiedDubins : public TiedDubins {
 public:
  bool preference_estimate(const Episode&, int, const float*, int, float*, float*) const override {
    return false;
  }
};

}  // namespace

// The policy scores the dubins candidates on estimated costs and makes exact only those a choice
// can depend on: every method chooses what the exact costs choose, along episodes (agents
// crossing, arriving, parked on their goals at speed 0), in both CAM evaluation orders.
TEST(Policy, EstimatedPreferenceCostsChooseWhatExactCostsChoose) {
  DubinsEnv dubins;
  ExactDubins exact;
  TiedDubins tied;
  ExactTiedDubins tied_exact;
  CamModel m = make_random_cam_model(32, 3, 11, 2, 5);
  m.threshold = 0.0f;
  int compared = 0, estimated = 0;
  for (auto [env, reference] :
       {std::pair<const Env*, const Env*>{&dubins, &exact}, {&tied, &tied_exact}}) {
    for (int k = 0; k < 3; ++k) {
      SceneParams p{"custom", 24, 6, 2.0, false, -1, 1, 3};
      auto ep = dubins.make_scene(p, 40 + k);
      ASSERT_TRUE(ep.ok());
      // a few agents start on their goals, at rest
      for (int i = 0; i < ep->n_agents; i += 6) {
        ep->goal[i] = ep->var(DubinsEnv::kX)[i];
        ep->goal[ep->n_agents + i] = ep->var(DubinsEnv::kY)[i];
        ep->var(DubinsEnv::kV)[i] = 0.0f;
      }
      std::vector<float> drive(2 * ep->n_agents);
      for (int step = 0; step < 40; ++step) {
        SwarmGraph g;
        EnvScratch es;
        dubins.build_graph(*ep, g, es);
        for (const Method* method :
             {&cam_method(), &cam_nodecomp_method(), &greedy_method(), &potential_field_method()}) {
          for (bool early : {true, false}) {
            if (!early && (method == &greedy_method() || method == &potential_field_method()))
              continue;
            PolicyConfig cfg;
            cfg.method = method;
            cfg.candidates = 500;
            cfg.early_exit = early;
            PolicyScratch s1, s2;
            std::vector<float> a1(2 * ep->n_agents), a2(2 * ep->n_agents);
            std::vector<ActionChoice> c1(ep->n_agents), c2(ep->n_agents);
            act_agents(*env, &m, cfg, *ep, g, 0, ep->n_agents, k, step, s1, a1.data(), c1.data());
            act_agents(*reference, &m, cfg, *ep, g, 0, ep->n_agents, k, step, s2, a2.data(),
                       c2.data());
            for (int i = 0; i < ep->n_agents; ++i) {
              ASSERT_EQ(c1[i].candidate, c2[i].candidate)
                  << method->name() << " early " << early << " scene " << k << " step " << step
                  << " agent " << i;
              ASSERT_EQ(c1[i].admissible, c2[i].admissible);
              ASSERT_EQ(c1[i].phi, c2[i].phi);
              ++compared;
            }
            ASSERT_EQ(a1, a2);
            if (method == &greedy_method()) {
              std::vector<float> cost(cfg.candidates), err(cfg.candidates),
                  cand(2 * cfg.candidates);
              for (int i = 0; i < ep->n_agents; ++i) {
                sample_candidates(k, i, step, cfg.candidates, 2, cand.data());
                estimated += env->preference_estimate(*ep, i, cand.data(), cfg.candidates,
                                                      cost.data(), err.data());
              }
            }
            if (method == &cam_method() && early) drive = a1;
          }
        }
        dubins.step(*ep, drive.data());
      }
    }
  }
  EXPECT_EQ(compared, 2 * 3 * 40 * 24 * 6);
  EXPECT_GT(estimated, 2 * 3 * 40 * 24 / 2) << "most agents' costs are estimated";
}

// The nominal action of the learned CBF methods takes the dubins lattice's costs estimated too
// and picks the point the exact costs pick (ties to the first): along episodes with agents
// parked on their goals, and with quantised costs, whose ties the estimates do not see.
TEST(Policy, EstimatedCostsGiveTheExactNominalAction) {
  DubinsEnv dubins;
  ExactDubins exact;
  TiedDubins tied;
  ExactTiedDubins tied_exact;
  int compared = 0, differ = 0;
  for (auto [env, reference] :
       {std::pair<const Env*, const Env*>{&dubins, &exact}, {&tied, &tied_exact}}) {
    auto ep = dubins.make_scene(SceneParams{"custom", 24, 6, 2.0, false, -1, 1, 3}, 41);
    ASSERT_TRUE(ep.ok());
    for (int i = 0; i < ep->n_agents; i += 6) {
      ep->goal[i] = ep->var(DubinsEnv::kX)[i];
      ep->goal[ep->n_agents + i] = ep->var(DubinsEnv::kY)[i];
      ep->var(DubinsEnv::kV)[i] = 0.0f;
    }
    for (int step = 0; step < 30; ++step) {
      const std::vector<float> u = nominal_actions(*env, *ep),
                               ref = nominal_actions(*reference, *ep);
      ASSERT_EQ(u, ref) << "step " << step;
      compared += ep->n_agents;
      // the lowest estimate alone would pick other points of the tied lattice
      if (env == &tied) {
        const int k = nominal_lattice_points(2), n = k * k;
        std::vector<float> lattice(2 * n), cost(n), err(n);
        for (int j = 0; j < n; ++j)
          for (int d = 0; d < 2; ++d)
            lattice[2 * j + d] = -1.0f + 2.0f * ((d == 0 ? j : j / k) % k) / (k - 1);
        for (int i = 0; i < ep->n_agents; ++i) {
          ASSERT_TRUE(env->preference_estimate(*ep, i, lattice.data(), n, cost.data(), err.data()));
          const size_t j = std::min_element(cost.begin(), cost.end()) - cost.begin();
          differ += lattice[2 * j] != u[2 * i] || lattice[2 * j + 1] != u[2 * i + 1];
        }
      }
      dubins.step(*ep, u.data());
    }
  }
  EXPECT_EQ(compared, 2 * 30 * 24);
  EXPECT_GT(differ, 0) << "the quantised costs tie";
}

namespace {

// the drone with no step reach (the potential field computes every next position), and one
// that counts the agents whose next positions it computes
class UnreachedDrone : public DroneEnv {
 public:
  float step_reach(const Episode&, int) const override {
    return std::numeric_limits<float>::infinity();
  }
};

class CountingDrone : public DroneEnv {
 public:
  mutable int calls = 0;
  void next_positions(const Episode& ep, int agent, const float* a, int n,
                      float* pos) const override {
    ++calls;
    DroneEnv::next_positions(ep, agent, a, n, pos);
  }
};

}  // namespace

// No candidate's next position moves farther than the drone's step reach, from any velocity.
TEST(Policy, DroneNextPositionsStayWithinTheStepReach) {
  DroneEnv drone;
  Stream rng(5, 0, 0, 0, StreamPurpose::kScene);
  Episode ep = DroneEnv::make_episode(std::vector<std::vector<float>>(9, {0.0f}), {}, {}, 32.0f,
                                      drone.spec().radius);
  std::vector<float> a(4 * 64), pos(3 * 64);
  double closest = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    for (int v = 0; v < 9; ++v) ep.var(v)[0] = rng.uniform(-1.6f, 1.6f);
    for (int d = 0; d < 3; ++d) ep.var(d)[0] = rng.uniform(0.0f, 32.0f);
    for (float& x : a) x = rng.uniform(-1.2f, 1.2f);
    const float reach = drone.step_reach(ep, 0);
    drone.next_positions(ep, 0, a.data(), 64, pos.data());
    for (int j = 0; j < 64; ++j) {
      double d2 = 0;
      for (int d = 0; d < 3; ++d) d2 += std::pow(pos[3 * j + d] - ep.var(d)[0], 2);
      ASSERT_LE(std::sqrt(d2), reach) << trial;
      closest = std::max(closest, std::sqrt(d2) / reach);
    }
  }
  EXPECT_GT(closest, 0.7) << "the reach is a tight bound";
}

// The potential field skips the next positions of drones with no neighbour in reach of its
// radius and still chooses what computing them all chooses.
TEST(Policy, PotentialFieldSkipsOnlyDronesWhoseFieldIsZero) {
  CountingDrone drone;
  UnreachedDrone reference;
  int compared = 0;
  for (int k = 0; k < 3; ++k) {
    SceneParams p{"custom", 32, 8, 1.5, false, -1, 1, 3};
    auto ep = drone.make_scene(p, 60 + k);
    ASSERT_TRUE(ep.ok()) << ep.error().message;
    Stream rng(61, k, 0, 0, StreamPurpose::kScene);
    for (int i = 0; i < ep->n_agents; ++i)
      for (int d = 0; d < 3; ++d) ep->var(DroneEnv::kVx + d)[i] = rng.uniform(-1.0f, 1.0f);
    for (int step = 0; step < 30; ++step) {
      SwarmGraph g;
      EnvScratch es;
      drone.build_graph(*ep, g, es);
      PolicyConfig cfg;
      cfg.method = &potential_field_method();
      cfg.candidates = 300;
      PolicyScratch s1, s2;
      std::vector<float> a1(4 * ep->n_agents), a2(4 * ep->n_agents);
      std::vector<ActionChoice> c1(ep->n_agents), c2(ep->n_agents);
      act_agents(drone, nullptr, cfg, *ep, g, 0, ep->n_agents, k, step, s1, a1.data(), c1.data());
      act_agents(reference, nullptr, cfg, *ep, g, 0, ep->n_agents, k, step, s2, a2.data(),
                 c2.data());
      for (int i = 0; i < ep->n_agents; ++i) {
        ASSERT_EQ(c1[i].candidate, c2[i].candidate)
            << "scene " << k << " step " << step << " agent " << i;
        ++compared;
      }
      drone.step(*ep, a1.data());
    }
  }
  EXPECT_EQ(compared, 3 * 30 * 32);
  // some drones were skipped, and some were not
  EXPECT_GT(drone.calls, compared / 10);
  EXPECT_LT(drone.calls, compared * 9 / 10);
}

// the registry: every method once, found by its name, with help; the list that help and errors
// print names every method in the registry's order
TEST(MethodRegistry, NamesEveryMethodOnceInOrder) {
  std::string list;
  const auto all = methods();
  ASSERT_EQ(all.size(), 8u);
  EXPECT_EQ(all[0], &default_method());
  for (size_t i = 0; i < all.size(); ++i) {
    list += i == 0 ? "" : i + 1 == all.size() ? " or " : ", ";
    list += all[i]->name();
    auto found = find_method(all[i]->name());
    ASSERT_TRUE(found.ok());
    EXPECT_EQ(*found, all[i]);
    EXPECT_GT(std::string(all[i]->help()).size(), 10u) << all[i]->name();
  }
  EXPECT_EQ(list, "cam, cam-nodecomp, greedy, potential-field, orca, ddpg, macbf or gcbfplus");
  EXPECT_EQ(list, method_names());
  const auto bad = find_method("ppo");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find(method_names()), std::string::npos);
}

// what each method needs is asked of it: its model kind, decomposition, its networks
TEST(MethodRegistry, EachMethodStatesWhatItNeeds) {
  EXPECT_EQ(cam_method().model_kind(), ModelKind::kCam);
  EXPECT_TRUE(cam_method().decomposes());
  EXPECT_EQ(cam_nodecomp_method().model_kind(), ModelKind::kCam);
  EXPECT_FALSE(cam_nodecomp_method().decomposes());
  EXPECT_FALSE(greedy_method().uses_model());
  EXPECT_FALSE(potential_field_method().uses_model());
  EXPECT_FALSE(orca_method().uses_model());
  for (const Method* m : {&cam_method(), &cam_nodecomp_method(), &greedy_method(),
                          &potential_field_method(), &orca_method()})
    EXPECT_EQ(m->learned(), nullptr) << m->name();
  ASSERT_EQ(ddpg_method().learned(), &ddpg_method());
  EXPECT_EQ(ddpg_method().model_kind(), ModelKind::kBaseline);
  EXPECT_STREQ(ddpg_method().second_network(), "critic");
  EXPECT_TRUE(ddpg_method().second_reads_action());
  EXPECT_STREQ(macbf_method().second_network(), "barrier");
  EXPECT_FALSE(macbf_method().second_reads_action());
  EXPECT_EQ(find_learned_method("macbf"), &macbf_method());
  EXPECT_EQ(find_learned_method("cam"), nullptr);
}

// where a method applies: the potential field needs positions, the learned baselines goal
// edges and a differentiable step, a CAM enough agents; the refusal names the envs that do
TEST(MethodRegistry, AMethodThatDoesNotFitTheEnvIsRefusedWithTheReason) {
  const Env* ur5 = find_env("ur5");
  const Env* car = find_env("car");
  ASSERT_TRUE(ur5 && car);
  for (const Method* m : methods()) EXPECT_TRUE(method_applies(*m, car->spec(), 8).ok());
  auto pf = method_applies(potential_field_method(), ur5->spec(), 3);
  ASSERT_FALSE(pf.ok());
  EXPECT_NE(pf.error().message.find("works on positions"), std::string::npos);
  auto ddpg = method_applies(ddpg_method(), ur5->spec(), 3);
  ASSERT_FALSE(ddpg.ok());
  EXPECT_NE(ddpg.error().message.find("(car, dubins, drone do)"), std::string::npos)
      << ddpg.error().message;
  auto orca = method_applies(orca_method(), ur5->spec(), 3);
  ASSERT_FALSE(orca.ok());
  EXPECT_NE(orca.error().message.find("positions and velocities"), std::string::npos);
  EXPECT_FALSE(method_applies(cam_method(), ur5->spec(), 1).ok());
  EXPECT_TRUE(method_applies(greedy_method(), ur5->spec(), 1).ok());
}

TEST(Policy, GreedyTakesTheLowestCostCandidate) {
  CarEnv car;
  Episode ep = CarEnv::make_episode({1.0f}, {1.0f}, {0.0f}, {}, {}, 4, 1.5f);
  ep.goal = {1.0f, 3.0f};  // straight up: the best turn is +0.75 (pi/2 / (2pi/3))
  SwarmGraph g;
  EnvScratch es;
  car.build_graph(ep, g, es);
  PolicyConfig cfg;
  cfg.method = &greedy_method();
  cfg.candidates = 2000;
  PolicyScratch s;
  float a = 0;
  const ActionChoice c = act_agent(car, nullptr, cfg, ep, g, 0, 5, 0, s, &a);
  EXPECT_NEAR(a, 0.75f, 0.01f);
  for (int j = 0; j < cfg.candidates; ++j) EXPECT_LE(s.cost[c.candidate], s.cost[j]);
}

// the learned baselines' field: obstacles only, the repulsion capped at distance 0.1
TEST(Policy, PotentialFieldCanIgnoreAgentsAndCapItsRepulsion) {
  CarEnv car;
  // agent 0 heads up to its goal; agent 1 sits 0.2 ahead of it, an obstacle 0.2 to its right
  Episode ep =
      CarEnv::make_episode({1.0f, 1.0f}, {1.0f, 1.2f}, {1.5707963f, 0.0f}, {1.2f}, {1.0f}, 4, 1.5f);
  ep.goal = {1.0f, 1.0f, 3.0f, 1.2f};  // x row, then y row
  SwarmGraph g;
  EnvScratch es;
  car.build_graph(ep, g, es);
  PolicyConfig cfg;
  cfg.method = &potential_field_method();
  cfg.candidates = 2000;
  PolicyScratch s;
  auto field_action = [&](const PolicyConfig& c) {
    float a = 0;
    act_agent(car, nullptr, c, ep, g, 0, 5, 0, s, &a);
    return a;
  };
  const float both = field_action(cfg);
  PolicyConfig obstacles_only = cfg;
  obstacles_only.field_agents = false;
  const float obstacles = field_action(obstacles_only);
  EXPECT_NE(both, obstacles) << "the agent ahead repels only in the baseline's field";
  // without the agent, the same as a scene without it
  Episode alone = CarEnv::make_episode({1.0f}, {1.0f}, {1.5707963f}, {1.2f}, {1.0f}, 4, 1.5f);
  alone.goal = {1.0f, 3.0f};
  SwarmGraph ga;
  car.build_graph(alone, ga, es);
  float a_alone = 0;
  act_agent(car, nullptr, cfg, alone, ga, 0, 5, 0, s, &a_alone);
  EXPECT_EQ(obstacles, a_alone);
  // capped at 0.1: an obstacle on the car is 0.05 from every next position, below the cap, so
  // every candidate's cost is 0.03 x its preference + 0.1 (1/0.1 - 1/0.4)^2
  PolicyConfig capped = obstacles_only;
  capped.field_min_distance = 0.1f;
  Episode on = CarEnv::make_episode({1.0f}, {1.0f}, {1.5707963f}, {1.0f}, {1.0f}, 4, 1.5f);
  on.goal = {1.0f, 3.0f};
  SwarmGraph go;
  car.build_graph(on, go, es);
  float a = 0;
  act_agent(car, nullptr, capped, on, go, 0, 5, 0, s, &a);
  std::vector<float> capped_cost(s.cost.begin(), s.cost.begin() + cfg.candidates);
  std::vector<float> pref(cfg.candidates), cand(cfg.candidates);
  sample_candidates(5, 0, 0, cfg.candidates, 1, cand.data());
  car.preference(on, 0, cand.data(), cfg.candidates, pref.data());
  const float rep = 0.1f * (10.0f - 2.5f) * (10.0f - 2.5f);
  for (int j = 0; j < cfg.candidates; j += 97)
    EXPECT_NEAR(capped_cost[j], 0.03f * pref[j] + rep, 1e-3f) << j;
}

TEST(Policy, CandidatesAreUniformInTheActionBoxAndKeyedByCaseAgentStep) {
  std::vector<float> a(4000), b(4000), c(4000);
  sample_candidates(3, 7, 11, 2000, 2, a.data());
  sample_candidates(3, 7, 11, 2000, 2, b.data());
  sample_candidates(3, 7, 12, 2000, 2, c.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean = 0;
  for (float v : a) {
    ASSERT_GE(v, -1.0f);
    ASSERT_LT(v, 1.0f);
    mean += v;
  }
  EXPECT_NEAR(mean / a.size(), 0.0, 0.05);
}

// with preferred_candidate the last candidate is the env's preferred action and the others are
// the uniform ones; an env without one (the car) keeps its uniform candidates; greedy then
// takes the preferred action, the lowest cost of the box
TEST(Policy, ThePreferredCandidateReplacesTheLastUniformOne) {
  const Env* ur5 = find_env("ur5");
  const std::vector<float> q = {0.5f, -1.0f, 1.0f, 0.0f, 0.2f, 0.0f, -1.5f, 1.5f, -1.0f, 0.0f};
  std::vector<float> g = q;
  for (int k = 0; k < 10; ++k) g[k] += 0.04f * static_cast<float>(k % 5) - 0.3f;
  Episode ep = Ur5Env::make_episode({0, 2}, q, g);
  const int n = 500, A = 5;
  std::vector<float> uniform(n * A), with(n * A), without(n * A);
  sample_candidates(9, 1, 4, n, A, uniform.data());
  make_candidates(*ur5, ep, true, 9, 1, 4, n, with.data());
  make_candidates(*ur5, ep, false, 9, 1, 4, n, without.data());
  EXPECT_EQ(without, uniform);
  EXPECT_TRUE(std::equal(with.begin(), with.end() - A, uniform.begin()));
  float pref[A];
  ASSERT_TRUE(ur5->preferred_action(ep, 1, pref));
  EXPECT_TRUE(std::equal(pref, pref + A, with.end() - A));
  EXPECT_FALSE(std::equal(pref, pref + A, uniform.end() - A));

  CarEnv car;
  Episode cep = CarEnv::make_episode({1.0f}, {1.0f}, {0.0f}, {}, {}, 4, 1.5f);
  std::vector<float> car_cand(n);
  make_candidates(car, cep, true, 9, 0, 4, n, car_cand.data());
  std::vector<float> car_uniform(n);
  sample_candidates(9, 0, 4, n, 1, car_uniform.data());
  // the car knows its preferred action too; the dynamic Dubins car does not
  EXPECT_TRUE(std::equal(car_cand.begin(), car_cand.end() - 1, car_uniform.begin()));
  float car_pref = 0;
  ASSERT_TRUE(car.preferred_action(cep, 0, &car_pref));
  EXPECT_EQ(car_cand.back(), car_pref);
  const Env& dubins = *find_env("dubins");
  auto dep = dubins.make_scene(*dubins.setting_params("mixed", 4, -1), 3);
  ASSERT_TRUE(dep.ok());
  std::vector<float> d_cand(2 * n), d_uniform(2 * n);
  make_candidates(dubins, *dep, true, 9, 0, 4, n, d_cand.data());
  sample_candidates(9, 0, 4, n, 2, d_uniform.data());
  EXPECT_EQ(d_cand, d_uniform);

  SwarmGraph graph;
  EnvScratch es;
  ur5->build_graph(ep, graph, es);
  PolicyConfig cfg;
  cfg.method = &greedy_method();
  cfg.candidates = n;
  cfg.preferred_candidate = true;
  PolicyScratch s;
  float actions[2 * A];
  ActionChoice choices[2];
  act_agents(*ur5, nullptr, cfg, ep, graph, 0, 2, 9, 4, s, actions, choices);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(choices[i].candidate, n - 1) << i;
    ASSERT_TRUE(ur5->preferred_action(ep, i, pref));
    for (int k = 0; k < A; ++k) EXPECT_FLOAT_EQ(actions[i * A + k], pref[k]) << i << " " << k;
  }
  cfg.preferred_candidate = false;
  act_agents(*ur5, nullptr, cfg, ep, graph, 0, 2, 9, 4, s, actions, choices);
  for (int i = 0; i < 2; ++i) EXPECT_NE(choices[i].candidate, n - 1) << i;
}

}  // namespace camx
