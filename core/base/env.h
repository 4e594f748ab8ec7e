// The interface every environment implements (one table of them lives in envs/registry).
// An Env is the const model of an environment: parameters only, shared by every thread;
// an Episode is the mutable data of one running episode.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/graph.h"
#include "core/base/result.h"
#include "core/base/spatial_grid.h"

namespace camx {

// how frames draw an env's episodes: agents in the plane, agents in a volume, robot arms
enum class EnvView { kPlanar, kVolume, kArms };

// a setting at an agent count (and a static setting's obstacle count, or a density)
struct SettingPoint {
  std::string setting;
  int agents = 0;
  int obstacles = -1;             // -1: the setting's
  std::optional<double> density;  // else the setting's
};

struct EnvSpec {
  std::string name;
  int state_dim = 0;                      // per-agent state variables
  int pos_dim = 0;                        // position (and goal) dimensions
  int action_dim = 0;                     // A, every action in [-1, 1]^A
  int edge_dim = 0;                       // E
  float radius = 1.5f;                    // observation radius (strict: distance < radius)
  float danger_dist = 0.3f;               // collision: distance < danger_dist
  float goal_dist = 0.45f;                // goal reached: distance < goal_dist
  int min_goal_dist = 1;                  // goal distance lower bound in cells
  float field_radius = 0.4f;              // D of the potential-field baseline (0.4 car, 0.5 drone)
  std::vector<std::string> state_names;   // (state_dim) for labels and landscape axes
  std::vector<std::string> action_names;  // (action_dim)
  // (state_dim, or empty: 0.5 each) how far a landscape's state axis reaches either side of the
  // state: the full turn (pi) for an angle, 0.5 for a position, a speed or a joint
  std::vector<float> state_reach;
  bool one_agent_per_subgraph = false;  // decomposition keeps one agent edge per subgraph
                                        // (UR5: one other arm)
  // what the rest of camx asks of an env instead of comparing its name
  EnvView view = EnvView::kPlanar;
  bool positions_as_state = true;         // state rows 0 .. pos_dim-1 are a position on the map, so
                                          // baselines that work on positions apply
  std::string state_kind = "positions";   // what the state is, for messages ("joint angles")
  bool measures_penetration = false;      // penetration() is implemented (recovery labels)
  bool preferred_action = false;          // preferred_action() is implemented
  bool velocity = false;                  // velocity() is implemented (ORCA applies)
  float cruise_speed = 0.0f;              // distance per step at the speed the env's preference
                                          // drives an agent (ORCA's time horizons)
  bool learned_baselines = false;         // goal edges, split contacts, a differentiable step and
                                          // edge features (DDPG-GNN and MACBF-GNN apply)
  bool robot_description = false;         // takes a robot description file (--urdf)
  int cam_min_agents = 1;                 // fewest agents a CAM can drive: an agent whose graph
                                          // holds only the other agents sees its own state
                                          // through their edges alone (UR5: 2)
  int slots = 0;                          // fixed places agents stand on (UR5: the arm bases),
                                          // 0 for none
  std::string default_setting = "mixed";  // of an evaluation
  std::string validation_setting = "train";  // of a training run's validation
  std::vector<std::string> settings;         // every setting it has, for messages
  // the default suite of `camx calibrate`: each setting it ships figures for, from small to
  // large
  std::vector<SettingPoint> calibration_points;
};

// What a scene is drawn from; every scene is a pure function of (SceneParams, case seed).
struct SceneParams {
  std::string setting;  // "train", "static", "dynamic", "mixed", "chase" or "custom"
  int agents = 0;
  int size = 0;                 // map side (cells), the map is [0, size]^2
  double density = 0.0;         // obstacle candidates = int(density * size^2)
  bool random_density = false;  // density ~ U(0, density) per scene (training)
  int min_obstacles = -1;       // >= 0: sample in doubling rounds until this many exist (static)
  int min_dist = 1;             // goal distance bounds in cell indices
  int max_dist = -1;            // < 0: unbounded
};

// what a run in a setting uses when it is not told otherwise
struct RunDefaults {
  int agents = 64;
  int candidates = 2000;
  int max_steps = 512;
  bool obstacle_count = false;  // the setting takes a count of obstacles (--obstacles: static)
  // one of the candidates is the env's preferred action (Env::preferred_action; ur5)
  bool preferred_candidate = false;
};

struct Episode {
  int n_agents = 0;
  int n_obstacles = 0;
  int state_dim = 0;
  int pos_dim = 0;
  float map_size = 0.0f;
  std::vector<float> state;     // (state_dim x n_agents), SoA: row s is variable s of all agents
  std::vector<float> goal;      // (pos_dim x n_agents)
  std::vector<float> obstacle;  // (2 x n_obstacles): x row then y row
  SpatialGrid obstacle_grid;    // obstacles are static: binned once per episode
  std::vector<int> slot;        // (n_agents) the fixed place of each agent (UR5: its arm
                                // base), empty for the swarm envs

  float* var(int s) { return state.data() + static_cast<size_t>(s) * n_agents; }
  const float* var(int s) const { return state.data() + static_cast<size_t>(s) * n_agents; }
  const float* goal_dim(int d) const { return goal.data() + static_cast<size_t>(d) * n_agents; }
  const float* obstacle_x() const { return obstacle.data(); }
  const float* obstacle_y() const { return obstacle.data() + n_obstacles; }
};

// per-worker buffers an env may use while building graphs and checking states
struct EnvScratch {
  SpatialGrid agent_grid;
  std::vector<int> neighbours;
  std::shared_ptr<void> env_state;  // what an env keeps per worker (UR5: collision objects)
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;

  // a setting's scene distribution (agents <= 0: the setting's default; obstacles: the static
  // setting's count, -1 elsewhere), or why the env has no such setting
  virtual Result<SceneParams> setting_params(const std::string& setting, int agents,
                                             int obstacles) const = 0;

  // a run's defaults in a setting (agents, candidates, step limit)
  virtual RunDefaults defaults(const std::string& setting) const = 0;

  // (params, case seed) => a fresh episode, or why it cannot be generated
  virtual Result<Episode> make_scene(const SceneParams& params, uint64_t case_seed) const = 0;

  // a scene given as arrays, as make_scene would draw it: state (state_dim x n, SoA), goals
  // (pos_dim x n), obstacles (2 x m: x row then y row), the map side; an error when the env
  // does not take given scenes
  virtual Result<Episode> given_scene(std::vector<float> /*state*/, std::vector<float> /*goal*/,
                                      std::vector<float> /*obstacle*/, float /*map_size*/) const {
    return Error{spec().name + " does not take scenes given as arrays"};
  }

  // an estimate of a scene's memory: the episode while it lives, and what drawing it takes on
  // top while it is drawn (for the runs' memory checks)
  struct SceneMemory {
    uint64_t episode = 0, making = 0;
  };
  virtual SceneMemory scene_memory(const SceneParams& p) const {
    const uint64_t n = static_cast<uint64_t>(std::max(p.agents, 0));
    return {4 * n * (2 * spec().state_dim + spec().pos_dim) + 4096, 4096};
  }

  // episode state => every agent's egocentric graph: its edges (within the radius, sorted by
  // type then sender index), perhaps without their features (graph.features false: callers that
  // write the features straight into their own arrays take them from write_features)
  virtual void build_topology(const Episode& ep, SwarmGraph& graph, EnvScratch& scratch) const = 0;
  // the features of graph's edges at ep's state into out (n_edges x E); envs whose
  // build_topology leaves none compute them, the rest copy them
  virtual void write_features(const Episode& /*ep*/, const SwarmGraph& graph, float* out) const {
    std::copy(graph.feature.begin(), graph.feature.begin() + graph.n_edges * graph.edge_dim, out);
  }
  // a graph of build_topology's with its features
  void complete_graph(const Episode& ep, SwarmGraph& graph) const {
    if (graph.features) return;
    graph.feature.resize(static_cast<size_t>(graph.n_edges) * graph.edge_dim);
    write_features(ep, graph, graph.feature.data());
    graph.features = true;
  }
  // the whole graph, features included
  void build_graph(const Episode& ep, SwarmGraph& graph, EnvScratch& scratch) const {
    build_topology(ep, graph, scratch);
    complete_graph(ep, graph);
  }

  // candidate actions (n x A) of one agent => preference costs (n), lower is better
  virtual void preference(const Episode& ep, int agent, const float* actions, int n,
                          float* cost) const = 0;

  // A cheap estimate of preference for the policy's candidate loop => cost (n) and err (n)
  // with |preference - cost| <= err for every candidate; false: no estimate (the default), the
  // policy computes the exact costs. The policy chooses what the exact costs choose either way
  // (it makes exact every cost a choice could depend on).
  virtual bool preference_estimate(const Episode& ep, int agent, const float* actions, int n,
                                   float* cost, float* err) const {
    (void)ep, (void)agent, (void)actions, (void)n, (void)cost, (void)err;
    return false;
  }

  // The action of the box [-1, 1]^A with the lowest preference cost for agent i => out (A),
  // when the env knows it in closed form; false (the default): it does not. With the policy's
  // preferred_candidate it replaces the last of an agent's uniform candidates.
  virtual bool preferred_action(const Episode& /*ep*/, int /*agent*/, float* /*out*/) const {
    return false;
  }

  // candidate actions (n x A) of one agent => its next positions (n x pos_dim); state
  // variables 0 .. pos_dim-1 of every env are the position
  virtual void next_positions(const Episode& ep, int agent, const float* actions, int n,
                              float* pos) const = 0;

  // agent i's velocity now, in position units per step (pos_dim values), where the env has one
  // (spec().velocity): what ORCA takes a neighbour's motion to be
  virtual bool velocity(const Episode& /*ep*/, int /*agent*/, float* /*v*/) const { return false; }

  // An upper bound on the distance agent i's position moves in one step under any action
  // (infinity, the default: unknown). The potential field skips the candidates' next positions
  // when no neighbour lies within its radius plus this of the agent.
  virtual float step_reach(const Episode& /*ep*/, int /*agent*/) const {
    return std::numeric_limits<float>::infinity();
  }

  // actions (n_agents x A) => the next state
  virtual void step(Episode& ep, const float* actions) const = 0;

  // actions (n_agents x A) => the actions as step applies them, in place: an agent the env
  // holds still gets zeros (the default changes nothing: every agent is always controlled).
  // Training with `applied_actions` records these instead of the chosen candidates, so that a
  // transition never pairs a state with a motion that did not happen
  virtual void applied_actions(const Episode& /*ep*/, float* /*actions*/) const {}

  // state => danger (n_agents) and at_goal (n_agents) flags
  virtual void check(const Episode& ep, uint8_t* danger, uint8_t* at_goal,
                     EnvScratch& scratch) const = 0;

  // state => each agent's total penetration into the danger zones it is in (sum over the
  // hazards in danger range of danger_dist - distance; 0 out of danger), for recovery labels in
  // training; false when the env does not measure it
  virtual bool penetration(const Episode& /*ep*/, float* /*depth*/, EnvScratch& /*scratch*/) const {
    return false;
  }

  // the learned baselines' goal -> agent edge of one agent (E floats): [0, 0, 1, the agent's own
  // non-position edge features, goal - position clipped to +-6 per axis], zero-padded; false
  // when the env has no goal edges
  virtual bool goal_edge(const Episode& /*ep*/, int /*agent*/, float* /*out*/) const {
    return false;
  }

  // state => each agent's contacts split by kind (within the danger distance of another agent;
  // of an obstacle), for the learned baselines' rewards; false when the env does not split them
  virtual bool contacts(const Episode& /*ep*/, uint8_t* /*with_agent*/, uint8_t* /*with_obstacle*/,
                        EnvScratch& /*scratch*/) const {
    return false;
  }

  // The learned baselines' differentiable one step (MACBF): one agent's state (state_dim) and
  // action => its next state, as `step` moves it, and d(next)/d(action) (state_dim x
  // action_dim, row-major; a row is zero where a clip holds it); false when the env has none.
  virtual bool step_agent(const float* /*state*/, const float* /*action*/, float* /*next*/,
                          float* /*jacobian*/) const {
    return false;
  }

  // The features of an edge into the agent of state `receiver` from `sender` (an agent's state
  // for an agent edge, an obstacle's position for an obstacle edge, the goal for a goal edge),
  // as build_graph and goal_edge write them, and their Jacobians (edge_dim x state_dim,
  // row-major) with respect to the receiver's state and, for agent edges, the sender's (either
  // may be null); false when the env has none.
  virtual bool edge_features(EdgeType /*type*/, const float* /*receiver*/, const float* /*sender*/,
                             float* /*out*/, float* /*d_receiver*/, float* /*d_sender*/) const {
    return false;
  }
};

}  // namespace camx
