// The one table of worlds camx runs: the swarm envs (egocentric graphs, a CAM GNN) and the
// single-agent worlds (no graph, an MLP CAM). Everything else finds an env here by name and then
// asks it (its spec and virtuals); nothing outside envs/ compares env names or casts envs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "core/base/result.h"
#include "core/base/single_world.h"
#include "core/policy/method.h"
#include "envs/arm_collision.h"
#include "envs/robot.h"

namespace camx {

// one row of the table: exactly one of swarm and single is set
struct World {
  std::string name;
  const Env* swarm = nullptr;
  const SingleWorld* single = nullptr;
};

// the world a run uses when none is named
inline constexpr const char* kDefaultWorld = "car";

// every world, swarm envs first, in the order help texts list them
const std::vector<World>& worlds();
// the world of that name, or null
const World* find_world(const std::string& name);
// "car, dubins, drone, ur5, point, dubins-single"
std::string world_names_text();
// the settings of the swarm envs, "car, dubins, drone: train, static, ...; ur5: ur5, train"
std::string settings_text();

// the swarm env of that name, or null
const Env* find_env(const std::string& name);
std::vector<std::string> env_names();
// the swarm envs with a capability of EnvSpec, e.g. &EnvSpec::measures_penetration: "car, dubins"
std::string env_names_with(bool EnvSpec::*capability);
// the env has a preferred action (Env::preferred_action), else why not: "the car env has no
// preferred action (ur5 has)"
Status preferred_action_applies(const EnvSpec& spec);

// whether a method works in an env with that many agents (Method::applies), the refusal of a
// learned baseline naming the envs that have what it needs: the one check of eval, sweeps,
// training and Python
Status method_applies(const Method& method, const EnvSpec& spec, int agents);
Status method_applies(const Method& method, const EnvSpec& spec);
// the single-agent world of that name, or null
const SingleWorld* find_single_world(const std::string& name);

// the env with the robot description of a URDF (package:// URIs searched in package_path,
// ':'-separated) instead of its built-in one; warnings about the description are added to
// `warnings`; an error for envs without a robot description (EnvSpec::robot_description)
Result<std::shared_ptr<const Env>> env_with_robot(const Env& env, const std::string& urdf,
                                                  const std::string& package_path,
                                                  std::vector<std::string>* warnings);
// a robot description for an env that takes one (loaded for drawing without an env)
Result<std::shared_ptr<const Robot>> load_env_robot(const Env& env, const std::string& urdf,
                                                    const std::string& package_path,
                                                    std::vector<std::string>* warnings);
// the description an env's frames draw (null for envs without one, or when it cannot load)
std::shared_ptr<const Robot> env_robot(const Env& env);

// what the frames of an env of robot arms draw besides the arms: each slot's base pose, the
// fixed boxes of the workspace, the joints per arm
struct ArmFixtures {
  std::vector<Eigen::Isometry3d> bases;  // (slots)
  std::vector<ArmBox> boxes;
  int dof = 0;
};
// null for envs without arms
const ArmFixtures* env_fixtures(const Env& env);

}  // namespace camx
