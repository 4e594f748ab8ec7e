// A training run's configuration and the keys of a training config file (`camx train
// CONFIG.yaml`). Every key is written once, in visit_train_keys: its name, its help, the method
// whose trainer reads it (none: every trainer), the values it takes and the field it sets. The
// reader, the checks of keys that do not apply and the key reference are all made from it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "core/base/env.h"
#include "core/base/result.h"
#include "core/nn/cam_model.h"
#include "core/policy/method.h"
#include "core/train/train_loss.h"

namespace camx {

// how validations are ranked: by their unsafe rate alone, or by the unsafe rate plus the rate
// of agents that missed their goals (states in danger and goals missed weigh alike)
enum class Selection { kSafety, kSafetyAndSuccess };
const char* selection_name(Selection s);
std::optional<Selection> parse_selection(const std::string& name);

// what CAM training reads beyond the common keys
struct CamTrainConfig {
  // with mix_every = k > 0, every k-th training scene (episodes k-1, 2k-1, ...) is drawn from
  // mix_scene instead (another setting, say the chasing game)
  SceneParams mix_scene;
  int mix_every = 0;
  // the initial weights (null: random ones from the seed; TrainConfig::init_file names them)
  std::shared_ptr<const CamModel> init;
  // probability that an agent of a training scene ignores phi for the whole episode and always
  // takes its goal-preferred candidate (its transitions are labelled and learned as the
  // others'), so that the CAM does not learn to count on its neighbours giving way
  double greedy_agents = 0;
  // the same probability for the mix_setting scenes alone (negative: greedy_agents)
  double mix_greedy_agents = -1;
  LossConfig loss;
  bool applied_actions = false;  // transitions record the actions as the env applies them
  bool recovery = false;  // recovery labels (transition_label); the env must measure penetration
};

// what DDPG training reads beyond the common keys
struct DdpgTrainConfig {
  double noise = 0.1;  // std of the Gaussian exploration noise on the actor
  int warmup = 100;    // first episodes exploring with the potential field
  // a collision ends the training episode (the reference's); false: it goes on, the reward
  // charging every collision
  bool end_on_collision = true;
  // > 0: the actor is a residual on the nominal controller, its action clip(nominal + residual x
  // tanh output) (as GCBF+'s policy); 0: the reference's, the action the squashed output
  double residual = 0;
};

// what MACBF training reads beyond the common keys
struct MacbfTrainConfig {
  int alternate = 10;  // episodes updating the barrier, then as many the actor
};

// what GCBF+ training reads beyond the common keys (the paper's defaults)
struct GcbfTrainConfig {
  int horizon = 32;           // look-ahead steps of the nominal controller that label a state
  double action_coef = 1e-4;  // weight of the policy's distance to the CBF-QP action
  double h_dot_coef = 0.2;    // weight of the barrier's decrease condition
  // which agents the loss calls safe: "all" that the look-ahead does not call unsafe, or
  // "rollout": those the collected episode keeps out of danger for `horizon` steps (the paper's
  // code), the others unlabelled
  std::string safe_labels = "all";
  double qp_alpha = 1.0;  // the class-K rate of the CBF-QP's condition (the paper's code: 0.1)
  // "adamw" (the paper's: decoupled weight decay) or "adam" (the decay added to the gradient)
  std::string optimizer = "adamw";
};

struct TrainConfig {
  std::string env = "car";
  // what is trained: a CAM (cam), or a learned baseline (ddpg, macbf, gcbfplus)
  const Method* method = &default_method();
  SceneParams scene;  // the training distribution (the cli fills it from the env)
  int hidden = 128, layers = 3;
  uint64_t seed = 0;
  int episodes = 2000;  // training episodes in all
  int max_steps = 256;  // per episode
  int candidates = 2000;
  bool preferred_candidate = false;  // the policy's (PolicyConfig::preferred_candidate)
  double explore = 0.1;              // probability of a random admissible (or any) candidate
  int update_every = 10;             // episodes between rounds of updates
  int updates = 20;                  // updates per round
  int batch = 256;                   // graphs per set and update
  double lr = 1e-3, weight_decay = 1e-8, clip = 5.0;
  size_t buffer = 100000;          // samples per replay buffer
  float threshold = 0.02f;         // admissible at evaluation (validation, the written model);
                                   // rollouts use 0
  int validate_every = 400;        // episodes between validations (and checkpoints)
  int validation_scenes = 50;      // fixed scenes, case seeds drawn from the training seed
  SceneParams validation_scene;    // their distribution (the cli: the training one by default)
  int validation_free_scenes = 0;  // the first k of them run once more without obstacles
  int validation_max_steps = 512;
  int plateau_patience = 2;  // validations without a lower unsafe rate before the lr drops
  double plateau_factor = 0.5, min_lr = 1e-5;
  int threads = 0;
  // what ranks validations (the best checkpoint, and the plateau scheduler's measure)
  Selection select = Selection::kSafety;
  std::string robot_description;  // ur5: the URDF trained with ("": the built-in one)
  // the file of the initial weights ("": random ones from the seed): a CAM's (cam.init) or the
  // learned baseline's (baseline_init), of the same env and sizes
  std::string init_file;
  std::shared_ptr<const BaselineModel> baseline_init;
  // each trainer's own keys
  CamTrainConfig cam;
  DdpgTrainConfig ddpg;
  MacbfTrainConfig macbf;
  GcbfTrainConfig gcbf;
};

// The values a number key takes: lo <= v <= hi (lo < v when lo_open), in the words of the
// message when it is out of range ("" for keys of any value of their type).
struct KeyRange {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false;
  const char* expected = "";
  // whether v is one of the values (any finite value when `expected` is "")
  bool holds(double v) const;
};

// One key of a training config: its name, help, the method whose trainer reads it ("": every
// trainer) and, for numbers, its range.
struct TrainKey {
  const char* name;
  const char* help;
  const char* method;
  KeyRange range;
  const char* kind = "";  // what its value must be, in words (train_keys() fills it)
  // false for a key that came after runs existed: a learned baseline's state fingerprint names
  // it only away from its default, so those runs keep theirs
  bool fingerprint_at_default = true;
};

// What a training config file says: the trainers' values (defaults where a key is not given),
// the words the planner resolves against the env (its settings, files and names), and which keys
// the file gives.
struct TrainFile {
  TrainConfig config;
  std::string method = "cam", select = "safety", setting = "train", mix_setting, validation_setting,
              init, urdf, package_path;
  int agents = 0, validation_agents = 0;
  double mix_density = 0;
  std::set<std::string> given;
  bool has(const std::string& key) const { return given.count(key) > 0; }
};

// the ranges the keys share
struct KeyRanges {
  static constexpr double inf = 1e308;
  KeyRange any{}, positive{0, inf, true, "a positive integer"},
      count{0, inf, false, "a non-negative integer"},
      probability{0, 1, false, "a probability in [0, 1]"},
      margin{0, inf, false, "a non-negative number"};
};

// the keys of the scenes, the network and the rollouts (the first part of visit_train_keys)
template <class F>
void visit_scene_keys(TrainFile& t, F& f) {
  const KeyRanges r;
  const KeyRange &any = r.any, &positive = r.positive, &probability = r.probability,
                 &margin = r.margin;
  TrainConfig& c = t.config;
  CamTrainConfig& cam = c.cam;
  f(TrainKey{"env", "the world (camx eval --help lists them)", "", any}, c.env);
  f(TrainKey{"method", "what is trained: cam (default), or a learned baseline: ddpg, macbf or gcbfplus", "",
             any},
    t.method);
  f(TrainKey{"seed", "training seed", "", any}, c.seed);
  f(TrainKey{"episodes", "training episodes", "", positive}, c.episodes);
  f(TrainKey{"setting",
             "the training scenes' setting (default train; camx eval --help lists each env's)", "",
             any},
    t.setting);
  f(TrainKey{"agents", "agents of the training scenes (default: the setting's)", "", positive},
    t.agents);
  f(TrainKey{"mix_setting",
             "a second setting (e.g. chase) of every mix_every-th training scene, with the same "
             "agents",
             "cam", any},
    t.mix_setting);
  f(TrainKey{"mix_every", "every how many training scenes come from mix_setting (default 2)", "cam",
             positive},
    cam.mix_every);
  f(TrainKey{"mix_density",
             "a fixed obstacle density (candidates per unit area) of the mix_setting scenes "
             "(default: the setting's own); 0 gives obstacle-free scenes",
             "cam", margin},
    t.mix_density);
  f(TrainKey{"mix_greedy_agents",
             "greedy_agents for the mix_setting scenes instead (default: greedy_agents); e.g. "
             "agents that ignore phi in the obstacle-free scenes only",
             "cam", probability},
    cam.mix_greedy_agents);
  f(TrainKey{"init",
             "start from these weights instead of random ones: a model file of the same method, "
             "env and sizes (a curriculum's earlier stage); relative to the config file",
             "", any},
    t.init);
  f(TrainKey{"hidden", "hidden width H", "", {1, 4096, false, "an integer in [1, 4096]"}},
    c.hidden);
  f(TrainKey{"layers", "message-passing layers K", "", {1, 16, false, "an integer in [1, 16]"}},
    c.layers);
  f(TrainKey{"max_steps", "steps per training episode", "", positive}, c.max_steps);
  f(TrainKey{"candidates",
             "candidate actions per agent and step",
             "",
             {1, 1000000, false, "an integer in [1, 1000000]"}},
    c.candidates);
  f(TrainKey{"preferred_candidate",
             "true: the last candidate of the rollouts and validations is the env's preferred "
             "action, where it has one (default false)",
             "", any},
    c.preferred_candidate);
  f(TrainKey{"explore", "probability of a random candidate", "", probability}, c.explore);
  f(TrainKey{"greedy_agents",
             "probability that a training agent ignores phi for its episode and always takes its "
             "goal-preferred candidate (default 0)",
             "cam", probability},
    cam.greedy_agents);
}

// the keys of the updates and the validations (the second part)
template <class F>
void visit_update_keys(TrainFile& t, F& f) {
  const KeyRanges r;
  constexpr double inf = KeyRanges::inf;
  const KeyRange &any = r.any, &positive = r.positive, &count = r.count, &margin = r.margin;
  TrainConfig& c = t.config;
  CamTrainConfig& cam = c.cam;
  f(TrainKey{"update_every", "episodes between rounds of updates", "", positive}, c.update_every);
  f(TrainKey{"updates", "updates per round", "", count}, c.updates);
  f(TrainKey{"batch", "graphs per set and update", "", positive}, c.batch);
  f(TrainKey{"buffer", "samples per replay buffer", "", positive}, c.buffer);
  f(TrainKey{"lr", "Adam learning rate", "", {0, inf, true, "a positive number"}}, c.lr);
  f(TrainKey{"weight_decay", "Adam weight decay", "", margin}, c.weight_decay);
  f(TrainKey{"clip", "gradient-norm clip", "", {0, inf, true, "a positive number"}}, c.clip);
  f(TrainKey{"gamma_free", "loss margin of free states", "cam", margin}, cam.loss.gamma_free);
  f(TrainKey{"gamma_danger", "loss margin of danger states", "cam", margin}, cam.loss.gamma_danger);
  f(TrainKey{"gamma_pair", "loss margin of consecutive free pairs", "cam", margin},
    cam.loss.gamma_pair);
  f(TrainKey{"lambda", "the pair term's lambda", "cam", margin}, cam.loss.lambda);
  f(TrainKey{"recovery",
             "label a transition that lowers an agent's penetration free (default false)", "cam",
             any},
    cam.recovery);
  f(TrainKey{"applied_actions",
             "record an agent the env holds still (an arm at its goal) with zero action, not the "
             "chosen one (default false)",
             "cam", any},
    cam.applied_actions);
  f(TrainKey{"threads", "worker threads (0: all cores)", "", count}, c.threads);
  f(TrainKey{"threshold",
             "admissibility threshold written into the model for evaluation",
             "",
             {-inf, inf, true, "a finite number"}},
    c.threshold);
  f(TrainKey{"validate_every", "episodes between validations and checkpoints", "", positive},
    c.validate_every);
  f(TrainKey{"validation_scenes",
             "fixed scenes of a validation",
             "",
             {1, 100000, false, "an integer in [1, 100000]"}},
    c.validation_scenes);
  f(TrainKey{"validation_free_scenes",
             "of those, how many are also run without obstacles (the first ones, obstacles "
             "removed)",
             "",
             {0, 100000, false, "an integer in [0, 100000]"}},
    c.validation_free_scenes);
  f(TrainKey{"validation_setting",
             "their setting (default: the env's validation setting, train but for the ur5's)", "",
             any},
    t.validation_setting);
  f(TrainKey{"validation_agents", "their agents (default: the setting's)", "", positive},
    t.validation_agents);
  f(TrainKey{"validation_max_steps", "step limit of a validation episode", "", positive},
    c.validation_max_steps);
  f(TrainKey{"select",
             "what makes a validation the best one and drives the lr schedule: safety (default: "
             "the lowest unsafe rate) or safety+success (the lowest unsafe rate plus missed-goal "
             "rate)",
             "", any},
    t.select);
  f(TrainKey{"urdf",
             "train (and validate) with this robot description (URDF with meshes) instead of the "
             "env's built-in one; relative to the config file",
             "", any},
    t.urdf);
  f(TrainKey{"package_path",
             "directories for the description's package:// mesh URIs, ':'-separated", "", any},
    t.package_path);
  f(TrainKey{"plateau_patience", "validations without improvement before the lr drops", "", count},
    c.plateau_patience);
  f(TrainKey{"plateau_factor", "factor of an lr drop", "", {0, 1, true, "a number in (0, 1]"}},
    c.plateau_factor);
  f(TrainKey{"min_lr", "lowest learning rate", "", margin}, c.min_lr);
}

// the keys of one learned baseline's trainer each (the third part)
template <class F>
void visit_baseline_keys(TrainFile& t, F& f) {
  const KeyRanges r;
  const KeyRange &any = r.any, &positive = r.positive, &count = r.count, &margin = r.margin;
  const KeyRange residual{0, 4, false, "a number in [0, 4]"};
  TrainConfig& c = t.config;
  f(TrainKey{"alternate", "episodes updating the barrier, then as many the actor (default 10)",
             "macbf", positive},
    c.macbf.alternate);
  f(TrainKey{"noise",
             "std of the Gaussian noise on the actor's exploration (default 0.1)",
             "ddpg",
             {0, 10, false, "a number in [0, 10]"}},
    c.ddpg.noise);
  f(TrainKey{"warmup", "first episodes exploring with the potential field (default 100)", "ddpg",
             count},
    c.ddpg.warmup);
  f(TrainKey{"horizon",
             "look-ahead steps: a state is unsafe for an agent when the nominal controller "
             "brings it into a collision within them (default 32)",
             "gcbfplus", count},
    c.gcbf.horizon);
  f(TrainKey{"action_coef",
             "weight of the policy's squared distance to the CBF-QP action (default 1e-4)",
             "gcbfplus", margin},
    c.gcbf.action_coef);
  f(TrainKey{"h_dot_coef", "weight of the barrier's decrease condition (default 0.2)",
             "gcbfplus", margin},
    c.gcbf.h_dot_coef);
  f(TrainKey{"safe_labels",
             "which agents are labelled safe: all (default: every agent the look-ahead does not "
             "label unsafe) or rollout (those the collected episode keeps out of danger for "
             "horizon steps, as the paper's code; the others are unlabelled)",
             "gcbfplus", any, "", false},
    c.gcbf.safe_labels);
  f(TrainKey{"qp_alpha",
             "class-K rate of the CBF-QP's condition h-dot + qp_alpha h >= 0 (default 1; the "
             "paper's code 0.1)",
             "gcbfplus", margin, "", false},
    c.gcbf.qp_alpha);
  f(TrainKey{"optimizer",
             "adamw (default: the paper's, the weight decay shrinking the weights beside the Adam "
             "step) or adam (the decay added to the gradient, as torch.optim.Adam; the shipped "
             "car model's)",
             "gcbfplus", any},
    c.gcbf.optimizer);
  f(TrainKey{"end_on_collision",
             "a collision ends the training episode, as the reference's (default true); false: "
             "it goes on and the reward charges every collision",
             "ddpg", any, "", false},
    c.ddpg.end_on_collision);
  f(TrainKey{"residual",
             "0 (default: the reference's actor, its action the tanh output) or the scale of an "
             "actor that is a residual on the env's nominal action: clip(nominal + residual x "
             "output), a change to the method (docs: the tuning protocol)",
             "ddpg", residual, "", false},
    c.ddpg.residual);
}

// f(key, field) for every key of a training config, once, in the order of the key reference
template <class F>
void visit_train_keys(TrainFile& t, F&& f) {
  visit_scene_keys(t, f);
  visit_update_keys(t, f);
  visit_baseline_keys(t, f);
}

// every key of a training config, in the order of visit_train_keys
const std::vector<TrainKey>& train_keys();
// the key of a name (one of train_keys())
const TrainKey& train_key(const std::string& name);

// Reads a training config: unknown keys (with the nearest valid key), repeated keys, wrong types,
// values out of a key's range and YAML syntax errors are reported with the file, line and
// column. Paths (init, urdf) are relative to the file.
Result<TrainFile> read_train_config(const std::string& path);

// the value of a key in a config or a file, as text (exact for numbers), or "" for an unknown key
std::string train_key_text(const TrainConfig& c, const std::string& key);
std::string train_key_text(const TrainFile& t, const std::string& key);

}  // namespace camx
