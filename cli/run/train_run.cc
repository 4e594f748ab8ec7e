#include "cli/run/train_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "cli/run/output.h"
#include "core/engine/task.h"
#include "core/io/dir_lock.h"
#include "core/io/input_file.h"
#include "core/io/memory.h"
#include "core/io/output_file.h"
#include "core/policy/baseline_model.h"
#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/macbf.h"
#include "core/train/trainer.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;

}  // namespace

std::string train_progress_text(int episode, int episodes, double rate, double unsafe,
                                double success, double loss, double lr) {
  char line[200];
  std::snprintf(line, sizeof line,
                "episodes %d/%d  %.1f episodes/s  unsafe %.4f  success %.3f  loss %.4f  lr %.2g  "
                "ETA %.0fs",
                episode, episodes, rate, unsafe, success, loss, lr,
                (episodes - episode) / std::max(rate, 1e-9));
  return line;
}

namespace {

// An estimate of a training run's memory: its replay buffers (CAM: free and danger samples;
// DDPG: transitions of two states; MACBF: free and danger states), a mini-batch's activations
// and gradients through the network, the training and validation scenes
Status check_train_memory(const TrainConfig& cfg, const Env& env) {
  const EnvSpec& s = env.spec();
  const uint64_t n = static_cast<uint64_t>(std::max(cfg.scene.agents, 1));
  const uint64_t state = n * 4 * (2 * s.state_dim + s.pos_dim + s.action_dim) + 128;
  const bool transitions = cfg.method->learned() && cfg.method->learned()->second_reads_action();
  const uint64_t per_sample = transitions ? 2 * state : state;
  const uint64_t buffers = mul_sat(mul_sat(transitions ? 1 : 2, cfg.buffer), per_sample);
  // a graph of n agents with ~8 edges each through `layers` layers of width `hidden`: values,
  // gradients and the tape, for both sets of a batch (and the next states of MACBF)
  const uint64_t edges = n * 8 + n;
  const uint64_t batch = mul_sat(mul_sat(static_cast<uint64_t>(cfg.batch) * 4, edges),
                                 mul_sat(static_cast<uint64_t>(cfg.hidden) * cfg.layers, 4 * 6));
  const uint64_t scenes = mul_sat(static_cast<uint64_t>(cfg.validation_scenes),
                                  env.scene_memory(cfg.validation_scene).episode) +
                          env.scene_memory(cfg.scene).episode + env.scene_memory(cfg.scene).making;
  const uint64_t total = add_sat(add_sat(buffers, batch), add_sat(scenes, kProcessBytes));
  return check_memory(total,
                      "buffers " + memory_text(buffers) + ", a batch " + memory_text(batch) +
                          ", scenes " + memory_text(scenes) + ", the process " +
                          memory_text(kProcessBytes),
                      "lower 'buffer', 'batch', 'hidden' or 'validation_scenes'");
}

}  // namespace

namespace {

// the method, the keys that do not apply to it, the selection and the world => plan.config,
// plan.world
Status plan_common(const std::string& f, const TrainFile& t, TrainPlan& plan) {
  TrainConfig& cfg = plan.config;
  if (cfg.validation_free_scenes > cfg.validation_scenes)
    return Error{f + ": key 'validation_free_scenes': expected at most validation_scenes (" +
                 std::to_string(cfg.validation_scenes) + "), got " +
                 std::to_string(cfg.validation_free_scenes)};
  auto m = find_method(t.method);
  if (!m || !is_trained(**m))
    return Error{f + ": key 'method': expected cam, " + learned_method_names() +
                 " (what is trained), got '" +
                 t.method + "'"};
  cfg.method = *m;
  // a key of one trainer given to another
  for (const TrainKey& key : train_keys())
    if (*key.method && t.has(key.name) && cfg.method->name() != std::string(key.method))
      return Error{f + ": key '" + key.name + "': applies to method " + key.method + " only"};
  auto sel = parse_selection(t.select);
  if (!sel)
    return Error{f + ": key 'select': expected safety or safety+success, got '" + t.select + "'"};
  cfg.select = *sel;
  if (cfg.gcbf.optimizer != "adamw" && cfg.gcbf.optimizer != "adam")
    return Error{f + ": key 'optimizer': expected adamw or adam, got '" + cfg.gcbf.optimizer +
                 "'"};
  if (cfg.gcbf.safe_labels != "all" && cfg.gcbf.safe_labels != "rollout")
    return Error{f + ": key 'safe_labels': expected all or rollout, got '" +
                 cfg.gcbf.safe_labels + "'"};
  plan.world = find_world(cfg.env);
  if (!plan.world)
    return Error{f + ": key 'env': unknown env '" + cfg.env + "' (expected one of " +
                 world_names_text() + ")"};
  if (t.has("mix_density") && !t.has("mix_setting"))
    return Error{f + ": key 'mix_density' needs key 'mix_setting'"};
  return Ok{};
}

// a single-agent world's run: the keys of the swarm envs refused
Status check_single_keys(const std::string& f, const TrainFile& t, const TrainConfig& cfg) {
  if (cfg.method != &cam_method())
    return Error{f + ": key 'method': the single-agent world " + cfg.env + " trains MLP CAMs only"};
  for (const char* key : {"setting", "agents", "mix_setting", "validation_setting",
                          "validation_agents", "validation_free_scenes"})
    if (t.has(key) &&
        (std::string(key) != "validation_free_scenes" || cfg.validation_free_scenes > 0))
      return Error{f + ": key '" + key + "': the single-agent world " + cfg.env +
                   " validates on its evaluation starts (there are no settings)"};
  if (t.has("greedy_agents"))
    return Error{f + ": key 'greedy_agents': the single-agent world " + cfg.env +
                 " has no other agents"};
  if (t.has("init"))
    return Error{f + ": key 'init': the single-agent world " + cfg.env +
                 " trains its MLP CAMs from random weights"};
  for (const char* key : {"urdf", "package_path"})
    if (t.has(key))
      return Error{f + ": key '" + key + "': the single-agent world " + cfg.env +
                   " has no robot description"};
  if (t.has("select"))
    return Error{f + ": key 'select': the single-agent world " + cfg.env +
                 " ranks validations by collisions, goals missed and states leaving the "
                 "admissible set"};
  return Ok{};
}

// the initial weights of a run (key init): a model of the method being trained (a CAM or the
// learned baseline), of the env and of the config's sizes
Status read_init(const std::string& f, const std::string& path, const EnvSpec& es,
                 TrainConfig& cfg) {
  std::string env, kind = "CAM";
  int hidden = 0, layers = 0, edge_dim = 0, action_dim = 0;
  if (const LearnedMethod* learned = cfg.method->learned()) {
    auto m = load_baseline_model(path);
    if (!m) return Error{f + ": key 'init': " + m.error().message};
    if (m->method != learned) {
      return Error{f + ": key 'init': " + path + " is a " + m->method->name() +
                   " model; this run trains " + learned->name()};
    }
    std::tie(env, kind, hidden, layers, edge_dim, action_dim) =
        std::tuple(m->env, std::string(m->method->name()) + " model", m->hidden, m->layers,
                   m->edge_dim, m->action_dim);
    cfg.baseline_init = std::make_shared<const BaselineModel>(std::move(*m));
  } else {
    auto m = load_cam_model(path);
    if (!m) return Error{f + ": key 'init': " + m.error().message};
    std::tie(env, hidden, layers, edge_dim, action_dim) =
        std::tuple(m->env, m->hidden, m->layers, m->edge_dim, m->action_dim);
    cfg.cam.init = std::make_shared<const CamModel>(std::move(*m));
  }
  if (env != es.name || hidden != cfg.hidden || layers != cfg.layers ||
      edge_dim != es.edge_dim || action_dim != es.action_dim)
    return Error{f + ": key 'init': " + path + " is a " + kind + " of env " + env + ", hidden " +
                 std::to_string(hidden) + ", layers " + std::to_string(layers) +
                 "; this run trains env " + cfg.env + ", hidden " + std::to_string(cfg.hidden) +
                 ", layers " + std::to_string(cfg.layers)};
  cfg.init_file = path;
  return Ok{};
}

// a swarm env's run: its robot description, the method's fit, the training scenes and
// the initial weights
Status plan_swarm_scenes(const std::string& f, const TrainFile& t, TrainPlan& plan) {
  TrainConfig& cfg = plan.config;
  // (a registry env lives as long as the program; an env with the config's description is owned)
  plan.env = std::shared_ptr<const Env>(std::shared_ptr<const Env>(), plan.world->swarm);
  if (t.has("urdf") || t.has("package_path")) {
    if (!t.has("urdf")) return Error{f + ": key 'package_path' needs key 'urdf'"};
    auto owned = env_with_robot(*plan.world->swarm, t.urdf, t.package_path, &plan.warnings);
    if (!owned) return Error{f + ": key 'urdf': " + owned.error().message};
    plan.env = *owned;
    cfg.robot_description = t.urdf;
  }
  const Env& env = *plan.env;
  if (auto st = method_applies(*cfg.method, env.spec()); !st)
    return Error{f + ": key 'method': " + st.error().message};
  const char* agents_key = t.has("agents") ? "agents" : "setting";
  auto tp = env.setting_params(t.setting, t.has("agents") ? t.agents : -1, -1);
  if (!tp) return Error{f + ": key '" + agents_key + "': " + tp.error().message};
  if (auto st = validate_scene_params(*tp); !st)
    return Error{f + ": key 'agents': " + st.error().message};
  cfg.scene = *tp;
  if (auto st = method_applies(*cfg.method, env.spec(), tp->agents); !st)
    return Error{f + ": key '" + agents_key + "': " + st.error().message};
  if (t.has("init")) return read_init(f, t.init, env.spec(), plan.config);
  return Ok{};
}

// the second training setting, the validation scenes and the memory the run needs
Status plan_mix_and_validation(const std::string& f, const TrainFile& t, TrainPlan& plan) {
  TrainConfig& cfg = plan.config;
  const Env& env = *plan.env;
  for (const char* key : {"mix_every", "mix_greedy_agents"})
    if (t.has(key) && !t.has("mix_setting"))
      return Error{f + ": key '" + key + "' needs key 'mix_setting'"};
  if (t.has("mix_setting")) {
    auto mp = env.setting_params(t.mix_setting, t.has("agents") ? t.agents : cfg.scene.agents, -1);
    if (!mp) return Error{f + ": key 'mix_setting': " + mp.error().message};
    if (t.has("mix_density")) {
      if (mp->min_obstacles >= 0)
        return Error{f + ": key 'mix_density': setting " + t.mix_setting +
                     " places a count of obstacles, not a density"};
      mp->density = t.mix_density;
      mp->random_density = false;
    }
    if (auto st = validate_scene_params(*mp); !st)
      return Error{f + ": key '" + (t.has("mix_density") ? "mix_density" : "mix_setting") +
                   "': " + st.error().message};
    cfg.cam.mix_scene = *mp;
    if (!t.has("mix_every")) cfg.cam.mix_every = 2;
  }
  if (cfg.cam.recovery && !env.spec().measures_penetration)
    return Error{f + ": key 'recovery': the " + cfg.env +
                 " env does not measure penetration (recovery labels need it; " +
                 env_names_with(&EnvSpec::measures_penetration) + " do)"};
  if (cfg.preferred_candidate)
    if (auto st = preferred_action_applies(env.spec()); !st)
      return Error{f + ": key 'preferred_candidate': " + st.error().message};
  // the validation scenes: the env's validation setting by default
  const std::string vs =
      t.has("validation_setting") ? t.validation_setting : env.spec().validation_setting;
  auto vp = env.setting_params(
      vs, t.has("validation_agents") ? t.validation_agents : env.defaults(vs).agents, -1);
  if (!vp) return Error{f + ": key 'validation_setting': " + vp.error().message};
  if (auto st = validate_scene_params(*vp); !st)
    return Error{f + ": key 'validation_agents': " + st.error().message};
  if (auto st = method_applies(*cfg.method, env.spec(), vp->agents); !st)
    return Error{f + ": key 'validation_agents': " + st.error().message};
  cfg.validation_scene = *vp;
  if (Status st = check_train_memory(cfg, env); !st) return Error{f + ": " + st.error().message};
  return Ok{};
}

}  // namespace

Result<TrainPlan> plan_train(const TrainRequest& a) {
  auto loaded = read_train_config(a.config);
  if (!loaded) return loaded.error();
  const TrainFile& t = *loaded;
  const std::string& f = a.config;
  TrainPlan plan;
  plan.request = a;
  plan.config = t.config;
  // the flags that override keys, within the keys' ranges
  for (const auto& [name, flag, field] : {std::tuple{"episodes", a.episodes, &plan.config.episodes},
                                          std::tuple{"threads", a.threads, &plan.config.threads}}) {
    if (!flag) continue;
    if (const KeyRange& r = train_key(name).range; !r.holds(*flag))
      return Error{std::string("--") + name + ": expected " + r.expected + ", got " +
                   std::to_string(*flag)};
    *field = *flag;
  }
  if (Status st = plan_common(f, t, plan); !st) return st.error();
  if (plan.world->single) {
    if (Status st = check_single_keys(f, t, plan.config); !st) return st.error();
    return plan;
  }
  if (Status st = plan_swarm_scenes(f, t, plan); !st) return st.error();
  if (Status st = plan_mix_and_validation(f, t, plan); !st) return st.error();
  return plan;
}

namespace {

// a trained model with the metadata of SPEC: arch, seed, episodes, version, its validation
TensorFile described(TensorFile m, const Trainer& trainer, const TrainConfig& cfg,
                     const std::optional<ValidationSummary>& v) {
  m.metadata["arch"] = trainer.arch();
  m.metadata["seed"] = std::to_string(cfg.seed);
  m.metadata["episodes"] = std::to_string(trainer.episode());
  m.metadata["camx_version"] = CAMX_VERSION;
  if (v) {
    m.metadata["validation_episode"] = std::to_string(v->episode);
    m.metadata["validation_safety_rate"] = std::to_string(1.0 - v->unsafe_rate);
    m.metadata["validation_success_rate"] = std::to_string(v->success_rate);
    if (v->leaving_share)
      m.metadata["validation_leaving_share"] = std::to_string(*v->leaving_share);
    else
      m.metadata["validation_reward"] = std::to_string(v->reward);
  }
  return m;
}

struct RunFiles {
  fs::path state, log, model, last;
  explicit RunFiles(const fs::path& out)
      : state(out / "state.safetensors"),
        log(out / "train_log.csv"),
        model(out / "model.safetensors"),
        last(out / "checkpoint.safetensors") {}
};

// --resume: the trainer restored from the state file, the log cut back to its episode => the
// seconds the run spent before
Result<double> resume_run(Trainer& trainer, const TrainPlan& plan, const RunFiles& files,
                          const RunHooks& hooks) {
  if (!trainer.resumable())
    return Error{"--resume: single-agent runs (" + plan.config.env +
                 ") take minutes and are not checkpointed for resuming; start over with --force"};
  auto state = read_safetensors(files.state.string());
  if (!state) return Error{"--resume: " + state.error().message};
  if (auto st = trainer.restore(*state, files.state.string()); !st) return st.error();
  const double wall_before = std::strtod(state->metadata["wall_s"].c_str(), nullptr);
  // rows written after the checkpoint are redone: keep the header and the complete rows up to
  // it. The first line that is not one (torn by a kill, or the zero bytes a power loss can leave
  // past the last sync) ends what is kept: the rows before the checkpoint were synced first.
  std::ifstream in(files.log);
  if (!in) return Error{"--resume: cannot read " + files.log.string()};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string kept;
  for (size_t at = 0, n = 0; at < text.size(); ++n) {
    const size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // a torn last line
    const std::string line = text.substr(at, end - at);
    if (n > 0) {
      char* rest = nullptr;
      const long episode = std::strtol(line.c_str(), &rest, 10);
      if (rest == line.c_str() || *rest != ',' || episode > trainer.episode()) break;
    }
    kept += line + "\n";
    at = end + 1;
  }
  std::string err;
  if (!write_atomic(files.log, kept, err)) return Error{"--resume: cannot rewrite the log: " + err};
  hooks.say("resuming " + files.state.string() + " at episode " +
            std::to_string(trainer.episode()));
  return wall_before;
}

// a new run: refused over another run's files (unless --force), the folder and the log's header
RunStatus start_run(const Trainer& trainer, const TrainRequest& a, const RunFiles& files) {
  const fs::path& held = trainer.resumable() ? files.state : files.model;
  if (path_exists(held) && !a.force)
    return bad_input(a.out + " already holds a training run (" + held.string() + "); pass " +
                     (trainer.resumable() ? "--resume to continue it or --force" : "--force") +
                     " to start over");
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) return bad_input("cannot write to the output directory " + a.out + ": " + ec.message());
  std::string err;
  if (!write_atomic(files.log, trainer.log_header(), err)) return failed(err);
  return {};
}

// a validation's checkpoint: the best model, the latest weights, then the state that resumes
// the run
Status checkpoint(const Trainer& trainer, const TrainConfig& cfg, const RunFiles& files,
                  const ValidationSummary& v, double wall) {
  if (v.best)
    if (Status st = write_safetensors(
            files.model.string(),
            described(trainer.best_model_file(), trainer, cfg, trainer.best_summary()));
        !st)
      return st;
  if (Status st = write_safetensors(files.last.string(),
                                    described(trainer.last_model_file(), trainer, cfg, v));
      !st)
    return st;
  if (!trainer.resumable()) return Ok{};
  TensorFile state = trainer.state();
  state.metadata["wall_s"] = std::to_string(wall);
  return write_safetensors(files.state.string(), state);
}

// the status line after a round
std::string status_text(const RoundReport& r, int episodes, double rate) {
  std::string text =
      train_progress_text(r.episode, episodes, rate, r.unsafe_rate, r.success_rate, r.loss, r.lr);
  if (r.validation) {
    char line[200];
    const ValidationSummary& v = *r.validation;
    char leaving[40] = "";
    if (v.leaving_share) std::snprintf(leaving, sizeof leaving, " leaving %.4f", *v.leaving_share);
    std::snprintf(line, sizeof line, "  | validation unsafe %.4f success %.3f%s%s", v.unsafe_rate,
                  v.success_rate, leaving, v.best ? " (best)" : "");
    text += line;
  }
  return text;
}

std::string final_report(const Trainer& trainer, const RunFiles& files, double wall) {
  const auto b = trainer.best_summary();
  std::ostringstream o;
  o << "trained " << trainer.episode() << " episodes in " << static_cast<long>(wall + 0.5) << " s; "
    << files.model.string();
  if (b) {
    o << " is the checkpoint of episode " << b->episode << " (validation safety "
      << 1.0 - b->unsafe_rate << ", success " << b->success_rate;
    if (b->leaving_share) o << ", leaving " << *b->leaving_share;
    o << ")";
  }
  o << "; log " << files.log.string() << "\n";
  return o.str();
}

// The round schedule of every trainer: rounds until done, each logged; at each validation a
// checkpoint; the best model as the run's model.
RunStatus run_rounds(Trainer& trainer, const TrainPlan& plan, const RunHooks& hooks,
                     std::string& report) {
  const TrainRequest& a = plan.request;
  const TrainConfig& cfg = plan.config;
  const RunFiles files{fs::path(a.out)};
  auto lock = DirLock::acquire(a.out, "camx train");
  if (!lock) return bad_input(lock.error().message);
  double wall_before = 0;  // seconds spent by the run before this process (resumed runs)
  if (a.resume) {
    auto before = resume_run(trainer, plan, files, hooks);
    if (!before) return bad_input(before.error().message);
    wall_before = *before;
  } else if (RunStatus st = start_run(trainer, a, files); !st.ok()) {
    return st;
  }
  auto log = LineAppender::open(files.log.string());
  if (!log) return failed(log.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  const int first_episode = trainer.episode();
  while (!trainer.done()) {
    const RoundReport r = trainer.next_round();
    // a log row the disk cannot take stops the run; the last checkpoint resumes it
    if (Status st = log->append(r.log_row); !st)
      return failed(st.error().message +
                    (trainer.resumable() ? "; --resume continues from the last checkpoint" : ""));
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // the state a checkpoint writes names the log's rows up to its episode: they are made
    // durable first, so that after a power loss a resume never finds the state ahead of the log
    if (r.validation) {
      if (Status st = log->sync(); !st) return failed(st.error().message);
      if (Status st = checkpoint(trainer, cfg, files, *r.validation, wall_before + el); !st)
        return failed(st.error().message);
    }
    if (hooks.status)
      hooks.status(status_text(r, cfg.episodes, (r.episode - first_episode) / std::max(el, 1e-9)),
                   trainer.done() || r.validation.has_value());
  }
  const double wall =
      wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // the final model is the best validation's checkpoint (it was written when it became best)
  if (!trainer.best_summary())
    if (Status st = write_safetensors(
            files.model.string(), described(trainer.best_model_file(), trainer, cfg, std::nullopt));
        !st)
      return failed(st.error().message);
  report = final_report(trainer, files, wall);
  return {};
}

}  // namespace

RunStatus run_train(const TrainPlan& plan, const RunHooks& hooks, std::string& report) {
  std::unique_ptr<Trainer> trainer = make_trainer(plan.env.get(), plan.world->single, plan.config);
  if (!trainer) return failed("no trainer for method " + std::string(plan.config.method->name()));
  return run_rounds(*trainer, plan, hooks, report);
}

}  // namespace camx::run
