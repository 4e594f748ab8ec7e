// The UR5 workspace of SPEC section 5: four arm bases, four static cubes, the fixed test starts
// and goals, and camx's built-in primitive description (scenarios/robots/ur5.urdf).
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "core/base/env.h"
#include "envs/arm_collision.h"

namespace camx::ur5 {

constexpr int kArms = 4;
constexpr int kDof = 5;  // shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2

// bases at (0,0,0), (0,0.7,0), (-0.7,0.7,0), (-0.7,0,0) with yaw 0, pi/2, pi, -pi/2
const std::vector<Eigen::Isometry3d>& bases();
const std::vector<ArmBox>& cubes();
// the fixed test starts and goals (radians), arm by arm
const double (&starts())[kArms][kDof];
const double (&goals())[kArms][kDof];

// the path of the built-in description in the source tree
std::string builtin_urdf();

// the settings: "ur5" (2, 3 or 4 arms from the fixed starts to the fixed goals; 2 and 3 are
// random subsets of the arms drawn from the case seed), "train" (2 arms on a random ordered
// pair of bases, random collision-free starts and goals in U(-3, 3)^5), "train-near" (as train,
// but every start one step from a contact) and "train-parked" (half its scenes as train, half
// with the first arm parked at its start and the second arm's goal within the goal distance of
// a contact)
Result<SceneParams> setting_params(const std::string& setting, int agents);

}  // namespace camx::ur5

namespace camx {

// Four UR5 arms and four cubes (SPEC section 5): state = 5 joint angles per arm, action = joint
// rates (q += 0.1 a clipped to the joint limits), the complete graph of arms with 18-float edges
// [onehot arm_j, q_j, onehot arm_i, q_i], decomposition one other arm per subgraph, collision
// = any contact with another arm or a cube, goal = joint distance below 0.3.
class Ur5Env : public Env {
 public:
  static constexpr float kRate = 0.1f;
  // the built-in primitive description (loaded when first asked for), or a loaded one
  Ur5Env();
  explicit Ur5Env(std::shared_ptr<const Robot> robot);
  const EnvSpec& spec() const override { return spec_; }
  // the arms' description, loaded on the first call (the built-in one from the source tree)
  Result<std::shared_ptr<const Robot>> robot() const;
  Result<SceneParams> setting_params(const std::string& setting, int agents,
                                     int obstacles) const override;
  // 4 arms (2 in training), 20000 candidates one of which is the preferred action, 256 steps
  // (SPEC sections 5 and 6)
  RunDefaults defaults(const std::string& setting) const override;
  Result<Episode> make_scene(const SceneParams& params, uint64_t case_seed) const override;
  void build_topology(const Episode& ep, SwarmGraph& graph, EnvScratch& scratch) const override;
  void preference(const Episode& ep, int agent, const float* actions, int n,
                  float* cost) const override;
  // the straight step to the goal, clip((q_goal - q) / 0.1, -1, 1): the cost is a sum over the
  // joints of a function of each joint's rate alone, each lowest there
  bool preferred_action(const Episode& ep, int agent, float* out) const override;
  void next_positions(const Episode& ep, int agent, const float* actions, int n,
                      float* pos) const override;
  void step(Episode& ep, const float* actions) const override;
  // an arm at its goal holds still (step skips it; the same test): zero rates
  void applied_actions(const Episode& ep, float* actions) const override;
  void check(const Episode& ep, uint8_t* danger, uint8_t* at_goal,
             EnvScratch& scratch) const override;

  // an episode of arms on the given bases (slots) at angles q (n x 5, arm-major), goals g
  static Episode make_episode(const std::vector<int>& slots, const std::vector<float>& q,
                              const std::vector<float>& g);

 private:
  // the description and the joint limits it gives, set once
  struct Arm {
    std::shared_ptr<const Robot> robot;
    std::string error;
    float lower[ur5::kDof], upper[ur5::kDof];
  };
  const Arm& arm() const;
  EnvSpec spec_;
  mutable std::once_flag loaded_;
  mutable Arm arm_;
};

}  // namespace camx
