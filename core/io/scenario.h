// Scenario files: YAML with the same keys as the command-line flags of `camx eval`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/base/result.h"

namespace camx {

// the names of camx eval's methods, as help and errors list them (core/policy/method.h)
const char* method_names();

// What an evaluation may be told, by a scenario file or by flags; unset fields take defaults.
struct EvalOptions {
  std::optional<std::string> env, setting, method, model, out, video, urdf, package_path;
  std::optional<int> agents, obstacles, size, cases, candidates, max_steps, threads, video_case;
  std::optional<double> density, threshold;
  std::optional<uint64_t> seed;
  std::optional<bool> preferred_candidate;

  // Calls f(key, help, field_of_o...) for every field, once, for any number of EvalOptions.
  // The key is the YAML key; the flag is the key with '-' for '_'.
  template <class F, class... O>
  static void visit(F&& f, O&... o) {
    f("env", "the world (camx eval --help lists them)", o.env...);
    f("setting", "the scene distribution (camx eval --help lists each env's)", o.setting...);
    f("agents", "number of agents", o.agents...);
    f("obstacles", "static setting: at least this many obstacles", o.obstacles...);
    f("size", "map side, overrides the setting's", o.size...);
    f("density", "obstacle candidates per unit area, overrides the setting's", o.density...);
    f("cases", "number of episodes (case seeds seed .. seed+cases-1)", o.cases...);
    f("seed", "base case seed", o.seed...);
    f("method", method_names(), o.method...);
    f("model", "model file (.safetensors): a CAM, or the ddpg or macbf baseline's", o.model...);
    f("candidates", "candidate actions per agent and step", o.candidates...);
    f("preferred_candidate",
      "true: the last candidate is the env's preferred action, where it has one (default: the "
      "env's)",
      o.preferred_candidate...);
    f("threshold", "admissible: phi > threshold (default: the model's)", o.threshold...);
    f("max_steps", "step limit per episode", o.max_steps...);
    f("threads", "worker threads (0: all cores)", o.threads...);
    f("out", "output directory", o.out...);
    f("video", "also render one episode as an H.264 MP4 video to this file", o.video...);
    f("video_case", "the case of the video (0 .. cases-1)", o.video_case...);
    f("urdf", "a robot description (URDF with meshes) instead of the env's built-in one",
      o.urdf...);
    f("package_path", "directories for the description's package:// mesh URIs, ':'-separated",
      o.package_path...);
  }

  // the fields set in `over` replace those of this
  void merge(const EvalOptions& over);
};

// What a training run may be told (`camx train CONFIG.yaml`); unset fields take defaults.
struct TrainOptions {
  std::optional<std::string> env;
  std::optional<uint64_t> seed;
  std::optional<int> episodes, agents, hidden, layers, max_steps, candidates, update_every, updates,
      batch, buffer, threads, validate_every, validation_scenes, validation_free_scenes,
      validation_agents, validation_max_steps, plateau_patience, alternate, warmup, mix_every;
  std::optional<std::string> setting, mix_setting, init, validation_setting, method, select, urdf,
      package_path;
  std::optional<bool> recovery, applied_actions, preferred_candidate;
  std::optional<double> explore, lr, weight_decay, clip, gamma_free, gamma_danger, gamma_pair,
      lambda, threshold, plateau_factor, min_lr, noise, greedy_agents, mix_density,
      mix_greedy_agents;

  template <class F, class... O>
  static void visit(F&& f, O&... o) {
    f("env", "the world (camx eval --help lists them)", o.env...);
    f("method", "what is trained: cam (default), or a learned baseline: ddpg or macbf",
      o.method...);
    f("seed", "training seed", o.seed...);
    f("episodes", "training episodes", o.episodes...);
    f("setting", "the training scenes' setting (default train; camx eval --help lists each env's)",
      o.setting...);
    f("agents", "agents of the training scenes (default: the setting's)", o.agents...);
    f("mix_setting",
      "cam: a second setting (e.g. chase) of every mix_every-th training scene, with the same "
      "agents",
      o.mix_setting...);
    f("mix_every", "cam: every how many training scenes come from mix_setting (default 2)",
      o.mix_every...);
    f("mix_density",
      "cam: a fixed obstacle density (candidates per unit area) of the mix_setting scenes instead "
      "of the setting's; 0 gives obstacle-free scenes",
      o.mix_density...);
    f("mix_greedy_agents",
      "cam: greedy_agents for the mix_setting scenes instead (default: greedy_agents); e.g. agents "
      "that ignore phi in the obstacle-free scenes only",
      o.mix_greedy_agents...);
    f("init",
      "cam: start from this CAM's weights (a model file of the same env and sizes) instead of "
      "random ones; relative to the config file",
      o.init...);
    f("hidden", "hidden width H", o.hidden...);
    f("layers", "message-passing layers K", o.layers...);
    f("max_steps", "steps per training episode", o.max_steps...);
    f("candidates", "candidate actions per agent and step", o.candidates...);
    f("preferred_candidate",
      "cam: true: the last candidate of the rollouts and validations is the env's preferred "
      "action, where it has one (default false)",
      o.preferred_candidate...);
    f("explore", "probability of a random candidate", o.explore...);
    f("greedy_agents",
      "cam: probability that a training agent ignores phi for its episode and always takes its "
      "goal-preferred candidate (default 0)",
      o.greedy_agents...);
    f("update_every", "episodes between rounds of updates", o.update_every...);
    f("updates", "updates per round", o.updates...);
    f("batch", "graphs per set and update", o.batch...);
    f("buffer", "samples per replay buffer", o.buffer...);
    f("lr", "Adam learning rate", o.lr...);
    f("weight_decay", "Adam weight decay", o.weight_decay...);
    f("clip", "gradient-norm clip", o.clip...);
    f("gamma_free", "loss margin of free states", o.gamma_free...);
    f("gamma_danger", "loss margin of danger states", o.gamma_danger...);
    f("gamma_pair", "loss margin of consecutive free pairs", o.gamma_pair...);
    f("lambda", "the pair term's lambda", o.lambda...);
    f("recovery", "label a transition that lowers an agent's penetration free (default false)",
      o.recovery...);
    f("applied_actions",
      "record an agent the env holds still (an arm at its goal) with zero action, not the "
      "chosen one (default false)",
      o.applied_actions...);
    f("threads", "worker threads (0: all cores)", o.threads...);
    f("threshold", "admissibility threshold written into the model for evaluation", o.threshold...);
    f("validate_every", "episodes between validations and checkpoints", o.validate_every...);
    f("validation_scenes", "fixed scenes of a validation", o.validation_scenes...);
    f("validation_free_scenes",
      "of those, how many are also run without obstacles (the first ones, obstacles removed)",
      o.validation_free_scenes...);
    f("validation_setting", "their setting: train (default), static, dynamic or mixed",
      o.validation_setting...);
    f("validation_agents", "their agents (default: the setting's)", o.validation_agents...);
    f("validation_max_steps", "step limit of a validation episode", o.validation_max_steps...);
    f("select",
      "what makes a validation the best one and drives the lr schedule: safety (default: the "
      "lowest unsafe rate) or safety+success (the lowest unsafe rate plus missed-goal rate)",
      o.select...);
    f("urdf",
      "train (and validate) with this robot description (URDF with meshes) instead of the env's "
      "built-in one; relative to the config file",
      o.urdf...);
    f("package_path", "directories for the description's package:// mesh URIs, ':'-separated",
      o.package_path...);
    f("plateau_patience", "validations without improvement before the lr drops",
      o.plateau_patience...);
    f("plateau_factor", "factor of an lr drop", o.plateau_factor...);
    f("min_lr", "lowest learning rate", o.min_lr...);
    f("alternate", "macbf: episodes updating the barrier, then as many the actor (default 10)",
      o.alternate...);
    f("noise", "ddpg: std of the Gaussian noise on the actor's exploration (default 0.1)",
      o.noise...);
    f("warmup", "ddpg: first episodes exploring with the potential field (default 100)",
      o.warmup...);
  }
};

// Reads a training config with the same checks as a scenario file.
Result<TrainOptions> read_train_config(const std::string& path);

// the keys a scenario file may hold
const std::vector<std::string>& scenario_keys();

// what a value of a field's type must look like, for messages: "an integer", ...
template <class T>
const char* expected_kind() {
  if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else if constexpr (std::is_same_v<T, bool>)
    return "true or false";
  else if constexpr (std::is_floating_point_v<T>)
    return "a number";
  else if constexpr (std::is_signed_v<T>)
    return "an integer";
  else
    return "a non-negative integer";
}

// Reads a scenario; unknown keys (with the nearest valid key), wrong types and YAML syntax
// errors are reported with file, line and column. A relative model path is resolved against
// the scenario file's directory, a relative out path against the working directory.
Result<EvalOptions> read_scenario(const std::string& path);

// "file:line:column" of a position given 0-based, for messages
std::string file_position(const std::string& path, int line, int column);

// the valid key closest to `key` by edit distance, or "" when none is close
std::string nearest_key(const std::string& key, const std::vector<std::string>& valid);

}  // namespace camx
