#include "envs/registry.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "envs/swarm_scene.h"

namespace camx {

TEST(Registry, OneTableHoldsEverySwarmEnvAndSingleAgentWorld) {
  EXPECT_EQ(world_names_text(), "car, dubins, drone, ur5, point, dubins-single");
  for (const World& w : worlds()) {
    EXPECT_NE(w.swarm == nullptr, w.single == nullptr) << w.name;
    EXPECT_EQ(find_world(w.name), &w);
    EXPECT_EQ(w.swarm ? w.swarm->spec().name : w.single->name, w.name);
  }
  EXPECT_EQ(find_world("nowhere"), nullptr);
  EXPECT_EQ(find_env("point"), nullptr);  // a single-agent world is not a swarm env
  EXPECT_NE(find_single_world("point"), nullptr);
  EXPECT_EQ(env_names(), (std::vector<std::string>{"car", "dubins", "drone", "ur5"}));
}

TEST(Registry, EverySettingAnEnvListsHasScenesAndDefaults) {
  for (const std::string& name : env_names()) {
    const Env& env = *find_env(name);
    const EnvSpec& spec = env.spec();
    ASSERT_FALSE(spec.settings.empty()) << name;
    EXPECT_NE(std::find(spec.settings.begin(), spec.settings.end(), spec.default_setting),
              spec.settings.end())
        << name;
    for (const std::string& setting : spec.settings) {
      const RunDefaults d = env.defaults(setting);
      auto p = env.setting_params(setting, d.agents, -1);
      ASSERT_TRUE(p.ok()) << name << " " << setting << ": " << p.error().message;
      EXPECT_EQ(p->agents, d.agents);
      EXPECT_TRUE(validate_scene_params(*p).ok()) << name << " " << setting;
      auto scene = env.make_scene(*p, 0);
      ASSERT_TRUE(scene.ok()) << name << " " << setting << ": " << scene.error().message;
      EXPECT_EQ(scene->n_agents, d.agents);
    }
    EXPECT_FALSE(env.setting_params("chaos", 3, -1).ok()) << name;
  }
}

// build_topology's edges with write_features' features are build_graph's graph, bit for bit, in
// every env (whether its topology leaves the features out or not)
TEST(Registry, EveryEnvsTopologyAndWrittenFeaturesAreItsGraph) {
  for (const std::string& name : env_names()) {
    const Env& env = *find_env(name);
    const RunDefaults d = env.defaults(env.spec().default_setting);
    auto p = env.setting_params(env.spec().default_setting, std::max(d.agents, 4), -1);
    ASSERT_TRUE(p.ok()) << name;
    auto ep = env.make_scene(*p, 3);
    ASSERT_TRUE(ep.ok()) << name;
    SwarmGraph whole, topology;
    EnvScratch scratch;
    env.build_graph(*ep, whole, scratch);
    env.build_topology(*ep, topology, scratch);
    EXPECT_TRUE(whole.features) << name;
    ASSERT_GT(whole.n_edges, 0) << name;
    EXPECT_EQ(topology.n_edges, whole.n_edges) << name;
    EXPECT_EQ(topology.offset, whole.offset) << name;
    EXPECT_EQ(topology.source, whole.source) << name;
    EXPECT_EQ(topology.type, whole.type) << name;
    std::vector<float> written(whole.feature.size(), -7.0f);
    env.write_features(*ep, topology, written.data());
    EXPECT_EQ(written, whole.feature) << name;
    env.complete_graph(*ep, topology);
    EXPECT_TRUE(topology.features) << name;
    EXPECT_EQ(topology.feature, whole.feature) << name;
  }
}

TEST(Registry, RobotDescriptionsBelongToTheEnvsThatTakeThem) {
  const Env& car = *find_env("car");
  const Env& arms = *find_env("ur5");
  EXPECT_EQ(env_robot(car), nullptr);
  ASSERT_NE(env_robot(arms), nullptr);          // the built-in one, loaded when first asked for
  EXPECT_EQ(env_robot(arms), env_robot(arms));  // once
  auto refused = env_with_robot(car, "x.urdf", "", nullptr);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("ur5"), std::string::npos) << refused.error().message;
  auto missing = env_with_robot(arms, "/nonexistent/arm.urdf", "", nullptr);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/arm.urdf"), std::string::npos);
  // what the rest of camx asks instead of the name
  EXPECT_EQ(arms.spec().view, EnvView::kArms);
  EXPECT_EQ(find_env("drone")->spec().view, EnvView::kVolume);
  EXPECT_EQ(car.spec().view, EnvView::kPlanar);
  EXPECT_FALSE(arms.spec().measures_penetration);
  EXPECT_TRUE(car.spec().measures_penetration);
  EXPECT_FALSE(arms.spec().positions_as_state);
}

// the frames of an env of arms ask it for the fixed parts of its workspace: a base per slot,
// the boxes, the joints per arm; the other envs have none
TEST(Registry, ArmFixturesComeFromTheEnvOfArms) {
  const ArmFixtures* f = env_fixtures(*find_env("ur5"));
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(static_cast<int>(f->bases.size()), find_env("ur5")->spec().slots);
  EXPECT_EQ(f->boxes.size(), 4u);
  EXPECT_EQ(f->dof, find_env("ur5")->spec().state_dim);
  for (const char* name : {"car", "dubins", "drone"})
    EXPECT_EQ(env_fixtures(*find_env(name)), nullptr);
}

// how far a landscape's state axis reaches is the env's: a full turn for its angles
TEST(Registry, EveryEnvGivesTheReachOfEachStateVariable) {
  for (const std::string& name : env_names()) {
    const EnvSpec& s = find_env(name)->spec();
    if (s.state_reach.empty()) continue;
    ASSERT_EQ(static_cast<int>(s.state_reach.size()), s.state_dim) << name;
    for (float r : s.state_reach) EXPECT_GT(r, 0.0f) << name;
  }
  const EnvSpec& drone = find_env("drone")->spec();
  for (int i = 6; i < 9; ++i) EXPECT_NEAR(drone.state_reach.at(i), 3.14159265f, 1e-6f);
  EXPECT_NEAR(find_env("car")->spec().state_reach.at(2), 3.14159265f, 1e-6f);
  EXPECT_FLOAT_EQ(find_env("car")->spec().state_reach.at(0), 0.5f);
}

}  // namespace camx
