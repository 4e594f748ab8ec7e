#include "envs/ur5.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/base/rng.h"
#include "core/io/shipped.h"

namespace camx::ur5 {

const std::vector<Eigen::Isometry3d>& bases() {
  static const std::vector<Eigen::Isometry3d> b = [] {
    const double pi = std::numbers::pi;
    const double xy[kArms][2] = {{0, 0}, {0, 0.7}, {-0.7, 0.7}, {-0.7, 0}};
    const double yaw[kArms] = {0, pi / 2, pi, -pi / 2};
    std::vector<Eigen::Isometry3d> out;
    for (int a = 0; a < kArms; ++a) {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.translation() = Eigen::Vector3d(xy[a][0], xy[a][1], 0);
      t.rotate(Eigen::AngleAxisd(yaw[a], Eigen::Vector3d::UnitZ()));
      out.push_back(t);
    }
    return out;
  }();
  return b;
}

const std::vector<ArmBox>& cubes() {
  static const std::vector<ArmBox> c = {
      {{0.3, 0.2, 0.5}, {0.1, 0.1, 0.1}},
      {{-0.3, 0.7, 0.4}, {0.1, 0.1, 0.05}},
      {{-0.65, 0.2, 0.6}, {0.05, 0.05, 0.05}},
      {{-0.3, -0.15, 0.2}, {0.05, 0.05, 0.3}},
  };
  return c;
}

const double (&starts())[kArms][kDof] {
  static const double s[kArms][kDof] = {{-1.1779, -0.3414, 0.5745, 0.4970, 0.0223},
                                        {-1.2718, -1.8337, -2.3275, -2.3395, -1.1448},
                                        {-0.8823, -1.5144, 1.8158, -0.9697, 0.5592},
                                        {-2.5443, -2.2023, -0.3280, -1.3407, 0.2624}};
  return s;
}

const double (&goals())[kArms][kDof] {
  static const double g[kArms][kDof] = {{-1.6204, -1.8012, 1.3837, -0.2504, -0.1386},
                                        {-0.8037, -0.8150, -0.2977, -2.1632, -1.3846},
                                        {-1.2907, -0.8662, -0.6167, 0.1944, -0.0410},
                                        {-0.4104, -2.2530, 2.2230, -0.3543, 0.0245}};
  return g;
}

std::string builtin_urdf() { return shipped_file("scenarios/robots/ur5.urdf"); }

}  // namespace camx::ur5

namespace camx::ur5 {

Result<SceneParams> setting_params(const std::string& setting, int agents) {
  SceneParams p;
  p.setting = setting;
  p.size = 2;  // no map (the arms' bases are fixed); 2 x 2 "cells" pass the swarm checks
  p.density = 0;
  p.min_dist = 0;
  p.max_dist = -1;
  if (setting == "train" || setting == "train-near" || setting == "train-parked") {
    p.agents = agents > 0 ? agents : 2;
    if (setting != "train-parked" && (p.agents < 2 || p.agents > kArms))
      return Error{"the ur5 setting " + setting + " has 2 to 4 arms, got " +
                   std::to_string(p.agents)};
    if (setting == "train-parked" && p.agents != 2)
      return Error{"the ur5 setting train-parked has 2 arms, got " + std::to_string(p.agents)};
  } else if (setting == "ur5") {
    p.agents = agents > 0 ? agents : 4;
    if (p.agents < 1 || p.agents > kArms)
      return Error{"the ur5 setting has 1 to 4 arms, got " + std::to_string(p.agents)};
  } else {
    return Error{"unknown setting '" + setting +
                 "' for the ur5 env (expected ur5, train, train-near or train-parked)"};
  }
  return p;
}

}  // namespace camx::ur5

namespace camx {

namespace {

float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

// the joint limits of a description (wide ones without it)
void set_limits(const Robot* robot, float* lower, float* upper) {
  for (int k = 0; k < ur5::kDof; ++k) {
    lower[k] = -6.2831853f;
    upper[k] = 6.2831853f;
  }
  if (robot)
    for (int k = 0; k < ur5::kDof; ++k) {
      const RobotJoint& j = robot->joints[robot->controlled[k]];
      lower[k] = static_cast<float>(std::max(j.lower, -1e6));
      upper[k] = static_cast<float>(std::min(j.upper, 1e6));
    }
}

EnvSpec ur5_spec() {
  EnvSpec spec_;
  spec_.name = "ur5";
  spec_.slots = ur5::kArms;
  spec_.state_dim = ur5::kDof;
  spec_.pos_dim = ur5::kDof;  // the goal is a joint configuration
  spec_.action_dim = ur5::kDof;
  spec_.edge_dim = 2 * (ur5::kArms + ur5::kDof);
  spec_.goal_dist = 0.3f;
  spec_.preferred_action = true;
  spec_.danger_dist = 0.0f;  // contact
  spec_.state_names = {"pan", "lift", "elbow", "wrist_1", "wrist_2"};
  spec_.action_names = {"pan rate", "lift rate", "elbow rate", "wrist_1 rate", "wrist_2 rate"};
  spec_.one_agent_per_subgraph = true;
  spec_.view = EnvView::kArms;
  spec_.positions_as_state = false;
  spec_.state_kind = "joint angles";
  spec_.robot_description = true;
  // the cubes are not in the graph: an arm's joints reach phi only through its edges to the
  // other arms, so a lone arm's graph is empty and phi the same for all of its states
  spec_.cam_min_agents = 2;
  spec_.default_setting = "ur5";
  spec_.validation_setting = "ur5";
  spec_.settings = {"ur5", "train", "train-near", "train-parked"};
  spec_.calibration_points = {{"ur5", 2, -1, {}}, {"ur5", 3, -1, {}}, {"ur5", 4, -1, {}}};
  return spec_;
}

}  // namespace

Ur5Env::Ur5Env() : spec_(ur5_spec()) {}

Ur5Env::Ur5Env(std::shared_ptr<const Robot> robot) : spec_(ur5_spec()) {
  std::call_once(loaded_, [&] {
    arm_.robot = std::move(robot);
    set_limits(arm_.robot.get(), arm_.lower, arm_.upper);
  });
}

const Ur5Env::Arm& Ur5Env::arm() const {
  std::call_once(loaded_, [&] {
    auto r = load_robot(ur5::builtin_urdf(), {}, ur5::kDof);
    if (r)
      arm_.robot = std::make_shared<const Robot>(std::move(*r));
    else
      arm_.error = r.error().message;
    set_limits(arm_.robot.get(), arm_.lower, arm_.upper);
  });
  return arm_;
}

Result<std::shared_ptr<const Robot>> Ur5Env::robot() const {
  const Arm& a = arm();
  if (!a.robot) return Error{"the ur5 env has no robot description: " + a.error};
  return a.robot;
}

Result<SceneParams> Ur5Env::setting_params(const std::string& setting, int agents, int) const {
  return ur5::setting_params(setting, agents);
}

RunDefaults Ur5Env::defaults(const std::string& setting) const {
  RunDefaults d;
  d.agents = setting == "ur5" ? 4 : 2;
  d.candidates = 20000;
  d.max_steps = 256;
  d.preferred_candidate = true;
  return d;
}

Episode Ur5Env::make_episode(const std::vector<int>& slots, const std::vector<float>& q,
                             const std::vector<float>& g) {
  Episode ep;
  const int n = static_cast<int>(slots.size());
  ep.n_agents = n;
  ep.state_dim = ep.pos_dim = ur5::kDof;
  ep.map_size = 2;  // no map; the traces' readers want a positive size
  ep.slot = slots;
  // SoA: row k is joint k of every arm
  ep.state.resize(static_cast<size_t>(n) * ur5::kDof);
  ep.goal.resize(ep.state.size());
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < ur5::kDof; ++k) {
      ep.state[static_cast<size_t>(k) * n + i] = q[static_cast<size_t>(i) * ur5::kDof + k];
      ep.goal[static_cast<size_t>(k) * n + i] = g[static_cast<size_t>(i) * ur5::kDof + k];
    }
  return ep;
}

namespace {

// the bases in a random order
std::vector<int> shuffled_bases(Stream& rng) {
  std::vector<int> all = {0, 1, 2, 3};
  for (int i = 0; i < ur5::kArms; ++i) std::swap(all[i], all[i + rng.below(ur5::kArms - i)]);
  return all;
}

// the fixed test scene of `agents` arms: all four, or a random subset kept in arm order, from
// their fixed starts to their fixed goals
void fixed_arms(int agents, Stream& rng, std::vector<int>& slots, std::vector<float>& q,
                std::vector<float>& g) {
  std::vector<int> all = {0, 1, 2, 3};
  if (agents < ur5::kArms) all = shuffled_bases(rng);
  slots.assign(all.begin(), all.begin() + agents);
  std::sort(slots.begin(), slots.end());
  for (int s : slots)
    for (int k = 0; k < ur5::kDof; ++k) {
      q.push_back(static_cast<float>(ur5::starts()[s][k]));
      g.push_back(static_cast<float>(ur5::goals()[s][k]));
    }
}

// the bases of a training scene of n arms: one of the 12 ordered pairs, or a random ordered
// subset
std::vector<int> training_slots(int n, Stream& rng) {
  if (n == 2) {
    const int pair = static_cast<int>(rng.below(12));
    const int a = pair / 3, b = (a + 1 + pair % 3) % ur5::kArms;
    return {a, b};
  }
  const std::vector<int> all = shuffled_bases(rng);
  return std::vector<int>(all.begin(), all.begin() + n);
}

}  // namespace

Result<Episode> Ur5Env::make_scene(const SceneParams& p, uint64_t case_seed) const {
  auto desc = robot();
  if (!desc) return desc.error();
  // the settings and their arm counts are checked in one place
  if (auto checked = ur5::setting_params(p.setting, p.agents); !checked)
    return checked.error();
  else if (checked->agents != p.agents)  // 0 asks setting_params for the default
    return Error{"the ur5 setting " + p.setting + " has 1 to 4 arms, got " +
                 std::to_string(p.agents)};
  Stream rng(case_seed, 0, 0, 0, StreamPurpose::kScene);
  std::vector<int> slots;
  std::vector<float> q, g;
  if (p.setting == "ur5") {
    fixed_arms(p.agents, rng, slots, q, g);
    return make_episode(slots, q, g);
  }
  const bool parked_setting = p.setting == "train-parked";
  const int n = p.agents;
  slots = training_slots(n, rng);
  // then collision-free starts and goals
  ArmCollision coll(*desc, ur5::bases(), ur5::cubes());
  constexpr int kAttempts = 10000;
  const Error none{
      "no collision-free ur5 configuration found in 10000 draws (a description whose "
      "links always touch the cubes?)"};
  auto contact_free = [&](const double* qd) {
    uint8_t hit[ur5::kArms];
    coll.check(slots.data(), n, qd, hit);
    return std::none_of(hit, hit + n, [](uint8_t h) { return h != 0; });
  };
  // a uniform contact-free configuration of the arms that also passes accept
  const auto anywhere = [](const double*) { return true; };
  auto draw = [&](std::vector<float>& out, const auto& accept) -> bool {
    double qd[ur5::kArms * ur5::kDof];
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      for (int k = 0; k < n * ur5::kDof; ++k) qd[k] = rng.uniform(-3.0f, 3.0f);
      if (contact_free(qd) && accept(qd)) {
        out.assign(qd, qd + n * ur5::kDof);
        return true;
      }
    }
    return false;
  };
  // whether one of 8 random moves of qd (move shifts a copy in place) touches
  auto contact_within = [&](const double* qd, const auto& move) {
    for (int probe = 0; probe < 8; ++probe) {
      double moved[ur5::kArms * ur5::kDof];
      std::copy(qd, qd + n * ur5::kDof, moved);
      move(moved);
      if (!contact_free(moved)) return true;
    }
    return false;
  };
  // train-near: every start is contact-free but one step from a contact (of 8 random steps
  // q += 0.1 a of all arms, a uniform in the action box, at least one touches), as the fixed
  // 4-arm start is; goals as in train. Uniform starts are rarely that tight
  if (p.setting == "train-near") {
    auto one_step = [&](double* qd) {
      for (int k = 0; k < n * ur5::kDof; ++k) qd[k] += Ur5Env::kRate * rng.uniform(-1.0f, 1.0f);
    };
    if (!draw(q, [&](const double* qd) { return contact_within(qd, one_step); }))
      return Error{"no ur5 start one step from a contact found in 10000 draws"};
    if (!draw(g, anywhere)) return none;
    return make_episode(slots, q, g);
  }
  // train-parked: half the scenes as in train; in the other half the first arm is parked (its
  // start is its goal, so it holds still from the first step) and the second arm's goal is a
  // contact-free configuration within the goal distance of a contact (of 8 joint-space steps of
  // length 0.3 from it, at least one touches the parked arm or a cube): the second arm has to
  // come to rest right beside the parked one, which uniform goals rarely ask
  if (!parked_setting || rng.below(2) == 0) {
    if (!draw(q, anywhere) || !draw(g, anywhere)) return none;
    return make_episode(slots, q, g);
  }
  if (!draw(q, anywhere)) return none;
  g = q;  // the parked arm: start = goal (the second arm's goal is drawn below)
  auto goal_step = [&](double* qd) {  // the second arm, a random direction of length 0.3
    double d[ur5::kDof], n2 = 0;
    for (double& v : d) {
      v = rng.uniform(-1.0f, 1.0f);
      n2 += v * v;
    }
    const double scale = spec_.goal_dist / std::sqrt(std::max(n2, 1e-12));
    for (int k = 0; k < ur5::kDof; ++k) qd[ur5::kDof + k] += scale * d[k];
  };
  double qd[2 * ur5::kDof];
  for (int k = 0; k < ur5::kDof; ++k) qd[k] = q[k];
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    for (int k = 0; k < ur5::kDof; ++k) qd[ur5::kDof + k] = rng.uniform(-3.0f, 3.0f);
    if (!contact_free(qd) || !contact_within(qd, goal_step)) continue;
    for (int k = 0; k < ur5::kDof; ++k) g[ur5::kDof + k] = static_cast<float>(qd[ur5::kDof + k]);
    return make_episode(slots, q, g);
  }
  return Error{"no ur5 goal beside a parked arm found in 10000 draws"};
}

// the whole graph, features included
void Ur5Env::build_topology(const Episode& ep, SwarmGraph& g, EnvScratch&) const {
  const int n = ep.n_agents, E = spec_.edge_dim, D = ur5::kDof, A = ur5::kArms;
  g.features = true;
  g.n_agents = n;
  g.edge_dim = E;
  g.n_edges = n * (n - 1);
  g.offset.resize(n + 1);
  g.source.resize(g.n_edges);
  g.type.assign(g.n_edges, kAgentEdge);
  g.feature.assign(static_cast<size_t>(g.n_edges) * E, 0.0f);
  int e = 0;
  for (int i = 0; i < n; ++i) {
    g.offset[i] = e;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      float* f = g.feature.data() + static_cast<size_t>(e) * E;
      f[ep.slot[j]] = 1.0f;
      for (int k = 0; k < D; ++k) f[A + k] = ep.var(k)[j];
      f[A + D + ep.slot[i]] = 1.0f;
      for (int k = 0; k < D; ++k) f[2 * A + D + k] = ep.var(k)[i];
      g.source[e++] = j;
    }
  }
  g.offset[n] = e;
}

void Ur5Env::next_positions(const Episode& ep, int i, const float* a, int n, float* pos) const {
  const Arm& m = arm();
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < ur5::kDof; ++k)
      pos[j * ur5::kDof + k] = clampf(ep.var(k)[i] + kRate * clampf(a[j * ur5::kDof + k], -1, 1),
                                      m.lower[k], m.upper[k]);
}

void Ur5Env::preference(const Episode& ep, int i, const float* a, int n, float* cost) const {
  const Arm& m = arm();
  float next[ur5::kDof];
  for (int j = 0; j < n; ++j) {
    float c = 0;
    for (int k = 0; k < ur5::kDof; ++k) {
      next[k] = clampf(ep.var(k)[i] + kRate * clampf(a[j * ur5::kDof + k], -1, 1), m.lower[k],
                       m.upper[k]);
      const float d = next[k] - ep.goal_dim(k)[i];
      c += d * d;
    }
    cost[j] = c;
  }
}

bool Ur5Env::preferred_action(const Episode& ep, int i, float* out) const {
  for (int k = 0; k < ur5::kDof; ++k)
    out[k] = clampf((ep.goal_dim(k)[i] - ep.var(k)[i]) / kRate, -1, 1);
  return true;
}

namespace {

// arm i is within the goal distance of its goal (joint space)
bool arm_at_goal(const Episode& ep, int i, float goal_dist) {
  float d2 = 0;
  for (int k = 0; k < ur5::kDof; ++k) {
    const float d = ep.var(k)[i] - ep.goal_dim(k)[i];
    d2 += d * d;
  }
  return std::sqrt(d2) < goal_dist;
}

}  // namespace

void Ur5Env::step(Episode& ep, const float* a) const {
  const Arm& m = arm();
  for (int i = 0; i < ep.n_agents; ++i) {
    // an arm at its goal is done and holds still there (the reference's episodes end when every
    // arm is done)
    if (arm_at_goal(ep, i, spec_.goal_dist)) continue;
    for (int k = 0; k < ur5::kDof; ++k) {
      float& q = ep.var(k)[i];
      q = clampf(q + kRate * clampf(a[i * ur5::kDof + k], -1, 1), m.lower[k], m.upper[k]);
    }
  }
}

void Ur5Env::applied_actions(const Episode& ep, float* a) const {
  for (int i = 0; i < ep.n_agents; ++i)
    if (arm_at_goal(ep, i, spec_.goal_dist))
      std::fill(a + i * ur5::kDof, a + (i + 1) * ur5::kDof, 0.0f);
}

void Ur5Env::check(const Episode& ep, uint8_t* danger, uint8_t* at_goal, EnvScratch& s) const {
  // per worker: the collision objects and the angles in double, kept across steps
  struct Worker {
    ArmCollision coll;
    std::vector<double> q;
  };
  const int n = ep.n_agents;
  if (!s.env_state)
    s.env_state =
        std::make_shared<Worker>(Worker{ArmCollision(arm().robot, ur5::bases(), ur5::cubes()), {}});
  auto& w = *static_cast<Worker*>(s.env_state.get());
  w.q.resize(static_cast<size_t>(n) * ur5::kDof);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < ur5::kDof; ++k) w.q[static_cast<size_t>(i) * ur5::kDof + k] = ep.var(k)[i];
    at_goal[i] = arm_at_goal(ep, i, spec_.goal_dist);
  }
  w.coll.check(ep.slot.data(), n, w.q.data(), danger);
}

}  // namespace camx
