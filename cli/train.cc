#include "cli/train.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/common.h"
#include "cli/single.h"
#include "core/scenario.h"
#include "core/single_world.h"
#include "core/train.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"

namespace camx::cli {

namespace {

namespace fs = std::filesystem;

int bad(const std::string& msg) {
  std::cerr << "camx train: " << msg << "\n";
  return 2;
}

// a config value outside its range => the message naming the key
template <class T>
std::string check(const std::string& file, const char* key, const std::optional<T>& v, bool ok,
                  const char* expected) {
  if (!v || ok) return "";
  return file + ": key '" + key + "': expected " + expected + ", got " + std::to_string(*v);
}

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

void print_train_progress(const std::string& text, bool tty, bool end_line) {
  if (tty)
    std::cerr << "\r" << text << "\033[K" << (end_line ? "\n" : "") << std::flush;
  else
    std::cerr << text << "\n";
}

int run_train(const TrainArgs& a) {
  auto loaded = read_train_config(a.config);
  if (!loaded) return bad(loaded.error().message);
  TrainOptions o = *loaded;
  if (a.episodes) o.episodes = a.episodes;
  if (a.threads) o.threads = a.threads;
  const std::string& f = a.config;
  for (const std::string& msg :
       {check(f, "episodes", o.episodes, o.episodes && *o.episodes > 0, "a positive integer"),
        check(f, "hidden", o.hidden, o.hidden && *o.hidden > 0 && *o.hidden <= 4096,
              "an integer in [1, 4096]"),
        check(f, "layers", o.layers, o.layers && *o.layers > 0 && *o.layers <= 16,
              "an integer in [1, 16]"),
        check(f, "max_steps", o.max_steps, o.max_steps && *o.max_steps > 0, "a positive integer"),
        check(f, "candidates", o.candidates,
              o.candidates && *o.candidates > 0 && *o.candidates <= 1000000,
              "an integer in [1, 1000000]"),
        check(f, "update_every", o.update_every, o.update_every && *o.update_every > 0,
              "a positive integer"),
        check(f, "updates", o.updates, o.updates && *o.updates >= 0, "a non-negative integer"),
        check(f, "batch", o.batch, o.batch && *o.batch > 0, "a positive integer"),
        check(f, "buffer", o.buffer, o.buffer && *o.buffer > 0, "a positive integer"),
        check(f, "threads", o.threads, o.threads && *o.threads >= 0, "a non-negative integer"),
        check(f, "explore", o.explore, o.explore && *o.explore >= 0 && *o.explore <= 1,
              "a probability in [0, 1]"),
        check(f, "lr", o.lr, o.lr && *o.lr > 0, "a positive number"),
        check(f, "weight_decay", o.weight_decay, o.weight_decay && *o.weight_decay >= 0,
              "a non-negative number"),
        check(f, "clip", o.clip, o.clip && *o.clip > 0, "a positive number"),
        check(f, "gamma_free", o.gamma_free, o.gamma_free && *o.gamma_free >= 0,
              "a non-negative number"),
        check(f, "gamma_danger", o.gamma_danger, o.gamma_danger && *o.gamma_danger >= 0,
              "a non-negative number"),
        check(f, "gamma_pair", o.gamma_pair, o.gamma_pair && *o.gamma_pair >= 0,
              "a non-negative number"),
        check(f, "lambda", o.lambda, o.lambda && *o.lambda >= 0, "a non-negative number"),
        check(f, "threshold", o.threshold, o.threshold && std::isfinite(*o.threshold),
              "a finite number"),
        check(f, "validate_every", o.validate_every, o.validate_every && *o.validate_every > 0,
              "a positive integer"),
        check(f, "validation_scenes", o.validation_scenes,
              o.validation_scenes && *o.validation_scenes > 0 && *o.validation_scenes <= 100000,
              "an integer in [1, 100000]"),
        check(f, "validation_agents", o.validation_agents,
              o.validation_agents && *o.validation_agents > 0, "a positive integer"),
        check(f, "validation_max_steps", o.validation_max_steps,
              o.validation_max_steps && *o.validation_max_steps > 0, "a positive integer"),
        check(f, "plateau_patience", o.plateau_patience,
              o.plateau_patience && *o.plateau_patience >= 0, "a non-negative integer"),
        check(f, "plateau_factor", o.plateau_factor,
              o.plateau_factor && *o.plateau_factor > 0 && *o.plateau_factor <= 1,
              "a number in (0, 1]"),
        check(f, "min_lr", o.min_lr, o.min_lr && *o.min_lr >= 0, "a non-negative number")}) {
    if (!msg.empty()) return bad(msg);
  }
  const std::string env_name = o.env.value_or("car");
  const Env* env = find_env(env_name);
  const SingleWorld* world = find_single_world(env_name);
  if (!env && !world) {
    std::string names;
    for (const std::string& n : env_names()) names += (names.empty() ? "" : ", ") + n;
    for (const std::string& n : single_world_names()) names += ", " + n;
    return bad(f + ": key 'env': unknown env '" + env_name + "' (expected one of " + names + ")");
  }

  TrainConfig cfg;
  cfg.env = env_name;
  cfg.seed = o.seed.value_or(cfg.seed);
  cfg.episodes = o.episodes.value_or(cfg.episodes);
  cfg.hidden = o.hidden.value_or(cfg.hidden);
  cfg.layers = o.layers.value_or(cfg.layers);
  cfg.max_steps = o.max_steps.value_or(cfg.max_steps);
  cfg.candidates = o.candidates.value_or(cfg.candidates);
  cfg.explore = o.explore.value_or(cfg.explore);
  cfg.update_every = o.update_every.value_or(cfg.update_every);
  cfg.updates = o.updates.value_or(cfg.updates);
  cfg.batch = o.batch.value_or(cfg.batch);
  cfg.buffer = static_cast<size_t>(o.buffer.value_or(static_cast<int>(cfg.buffer)));
  cfg.lr = o.lr.value_or(cfg.lr);
  cfg.weight_decay = o.weight_decay.value_or(cfg.weight_decay);
  cfg.clip = o.clip.value_or(cfg.clip);
  cfg.loss.gamma_free = static_cast<float>(o.gamma_free.value_or(cfg.loss.gamma_free));
  cfg.loss.gamma_danger = static_cast<float>(o.gamma_danger.value_or(cfg.loss.gamma_danger));
  cfg.loss.gamma_pair = static_cast<float>(o.gamma_pair.value_or(cfg.loss.gamma_pair));
  cfg.loss.lambda = static_cast<float>(o.lambda.value_or(cfg.loss.lambda));
  cfg.threshold = static_cast<float>(o.threshold.value_or(cfg.threshold));
  cfg.recovery = o.recovery.value_or(false);
  cfg.validate_every = o.validate_every.value_or(cfg.validate_every);
  cfg.validation_scenes = o.validation_scenes.value_or(cfg.validation_scenes);
  cfg.validation_max_steps = o.validation_max_steps.value_or(cfg.validation_max_steps);
  cfg.plateau_patience = o.plateau_patience.value_or(cfg.plateau_patience);
  cfg.plateau_factor = o.plateau_factor.value_or(cfg.plateau_factor);
  cfg.min_lr = o.min_lr.value_or(cfg.min_lr);
  cfg.threads = o.threads.value_or(0);
  if (world) {
    if (o.validation_setting || o.validation_agents)
      return bad(f + ": key '" + (o.validation_setting ? "validation_setting" : "validation_agents") +
                 "': the single-agent world " + env_name +
                 " validates on its evaluation starts (there are no settings)");
    return run_single_train(a, cfg, *world);
  }
  cfg.scene = *setting_params(env->spec(), "train", -1, -1);
  if (cfg.recovery) {
    EnvScratch es;  // an env that measures penetration says so on an empty episode
    if (!env->penetration(Episode{}, nullptr, es))
      return bad(f + ": key 'recovery': the " + env_name +
                 " env does not measure penetration (recovery labels need it; car, dubins and "
                 "drone do)");
  }
  {
    // the UR5 validates on its fixed test starts with 4 arms, the swarms on training scenes
    const bool arms = env_name == "ur5";
    const std::string vs = o.validation_setting.value_or(arms ? "ur5" : "train");
    auto vp = setting_params(
        env->spec(), vs,
        o.validation_agents.value_or(arms ? 4 : vs == "train" || vs == "static" ? 3 : 64), -1);
    if (!vp) return bad(f + ": key 'validation_setting': " + vp.error().message);
    if (auto st = validate_scene_params(*vp); !st)
      return bad(f + ": key 'validation_agents': " + st.error().message);
    cfg.validation_scene = *vp;
  }

  const fs::path out(a.out);
  const fs::path state_path = out / "state.safetensors", log_path = out / "train_log.csv";
  const fs::path model_path = out / "model.safetensors", last_path = out / "checkpoint.safetensors";
  Trainer trainer(*env, cfg);
  double wall_before = 0;  // seconds spent by the run before this process (resumed runs)
  std::error_code ec;
  if (a.resume) {
    auto state = read_safetensors(state_path.string());
    if (!state) return bad("--resume: " + state.error().message);
    if (auto st = trainer.restore(*state, state_path.string()); !st) return bad(st.error().message);
    wall_before = std::strtod(state->metadata["wall_s"].c_str(), nullptr);
    // rows written after the checkpoint are redone: keep the header and the rows up to it
    std::ifstream in(log_path);
    if (!in) return bad("--resume: cannot read " + log_path.string());
    std::string kept, line;
    for (int n = 0; std::getline(in, line); ++n) {
      if (n > 0 && std::atol(line.c_str()) > trainer.episode()) break;
      kept += line + "\n";
    }
    std::string err;
    if (!write_atomic(log_path, kept, err)) return bad("--resume: cannot rewrite the log: " + err);
    if (!a.quiet)
      std::cerr << "resuming " << state_path.string() << " at episode " << trainer.episode()
                << "\n";
  } else {
    if (fs::exists(state_path) && !a.force) {
      return bad(a.out + " already holds a training run (" + state_path.string() +
                 "); pass --resume to continue it or --force to start over");
    }
    fs::create_directories(out, ec);
    std::ofstream log(log_path, std::ios::trunc);
    if (ec || !log) return bad("cannot write to the output directory " + a.out);
    log << "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,relabelled,"
           "admissible_ratio,val_unsafe_rate,val_success_rate,val_reward,val_best\n";
  }
  std::ofstream log(log_path, std::ios::app);
  if (!log) return bad("cannot append to " + log_path.string());

  // a trained model with the metadata of SPEC / the issue: env, dims, threshold, seed, ...
  auto described = [&](CamModel m, const std::optional<Validation>& v) {
    m.metadata["arch"] = "cam-gnn";
    m.metadata["seed"] = std::to_string(cfg.seed);
    m.metadata["episodes"] = std::to_string(trainer.episode());
    m.metadata["camx_version"] = CAMX_VERSION;
    if (v) {
      m.metadata["validation_episode"] = std::to_string(v->episode);
      m.metadata["validation_safety_rate"] = std::to_string(1.0 - v->unsafe_rate);
      m.metadata["validation_success_rate"] = std::to_string(v->success_rate);
      m.metadata["validation_reward"] = std::to_string(v->reward);
    }
    return m;
  };
  auto write_model = [&](const fs::path& path, const CamModel& m) -> bool {
    if (auto st = write_safetensors(path.string(), cam_model_to_tensors(m)); !st) {
      std::cerr << "camx train: " << st.error().message << "\n";
      return false;
    }
    return true;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const int first_episode = trainer.episode();
  const bool tty = isatty(STDERR_FILENO) != 0;
  double last_print = -1e9;
  while (!trainer.done()) {
    const TrainLogRow r = trainer.round();
    char line[320];
    int len = std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%.6f,%.3g,%.6f,%.6f,%lld,%.6f,",
                            r.episode, r.loss.free, r.loss.danger, r.loss.pair, r.loss.total(),
                            r.lr, r.unsafe_rate, r.success_rate,
                            static_cast<long long>(r.relabelled), r.admissible_ratio);
    if (r.validation) {
      std::snprintf(line + len, sizeof line - len, "%.6f,%.6f,%.6f,%d\n", r.validation->unsafe_rate,
                    r.validation->success_rate, r.validation->reward, r.validation->best ? 1 : 0);
    } else {
      std::snprintf(line + len, sizeof line - len, ",,,\n");
    }
    log << line << std::flush;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.validation) {
      // checkpoint: the best model, the latest weights, then the state that resumes the run
      CamModel last = trainer.model();
      last.threshold = cfg.threshold;
      if (r.validation->best &&
          !write_model(model_path, described(trainer.best_model(), trainer.best_validation())))
        return 1;
      if (!write_model(last_path, described(last, r.validation))) return 1;
      TensorFile state = trainer.state();
      state.metadata["wall_s"] = std::to_string(wall_before + el);
      if (auto st = write_safetensors(state_path.string(), state); !st) {
        std::cerr << "camx train: " << st.error().message << "\n";
        return 1;
      }
    }
    if (!a.quiet && (el - last_print >= (tty ? 0.5 : 10.0) || trainer.done() || r.validation)) {
      last_print = el;
      const double rate = (r.episode - first_episode) / std::max(el, 1e-9);
      std::string text = train_progress_text(r.episode, cfg.episodes, rate, r.unsafe_rate,
                                             r.success_rate, r.loss.total(), r.lr);
      if (r.validation) {
        std::snprintf(line, sizeof line, "  | validation unsafe %.4f success %.3f%s",
                      r.validation->unsafe_rate, r.validation->success_rate,
                      r.validation->best ? " (best)" : "");
        text += line;
      }
      print_train_progress(text, tty, trainer.done() || r.validation.has_value());
    }
  }
  const double wall =
      wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // the final model is the best validation's checkpoint (it was written when it became best)
  if (!trainer.best_validation() &&
      !write_model(model_path, described(trainer.best_model(), std::nullopt)))
    return 1;
  const auto& b = trainer.best_validation();
  std::cout << "trained " << trainer.episode() << " episodes in " << static_cast<long>(wall + 0.5)
            << " s; " << model_path.string();
  if (b)
    std::cout << " is the checkpoint of episode " << b->episode << " (validation safety "
              << 1.0 - b->unsafe_rate << ", success " << b->success_rate << ")";
  std::cout << "; log " << log_path.string() << "\n";
  return 0;
}

}  // namespace camx::cli
