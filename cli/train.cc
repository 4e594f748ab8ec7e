#include "cli/train.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/scenario.h"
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

int run_train(const TrainArgs& a) {
  auto loaded = read_train_config(a.config);
  if (!loaded) return bad(loaded.error().message);
  TrainOptions o = *loaded;
  if (a.episodes) o.episodes = a.episodes;
  if (a.threads) o.threads = a.threads;
  const std::string& f = a.config;
  for (const std::string& msg : {
           check(f, "episodes", o.episodes, o.episodes && *o.episodes > 0, "a positive integer"),
           check(f, "hidden", o.hidden, o.hidden && *o.hidden > 0 && *o.hidden <= 4096, "an integer in [1, 4096]"),
           check(f, "layers", o.layers, o.layers && *o.layers > 0 && *o.layers <= 16, "an integer in [1, 16]"),
           check(f, "max_steps", o.max_steps, o.max_steps && *o.max_steps > 0, "a positive integer"),
           check(f, "candidates", o.candidates, o.candidates && *o.candidates > 0 && *o.candidates <= 1000000, "an integer in [1, 1000000]"),
           check(f, "update_every", o.update_every, o.update_every && *o.update_every > 0, "a positive integer"),
           check(f, "updates", o.updates, o.updates && *o.updates >= 0, "a non-negative integer"),
           check(f, "batch", o.batch, o.batch && *o.batch > 0, "a positive integer"),
           check(f, "buffer", o.buffer, o.buffer && *o.buffer > 0, "a positive integer"),
           check(f, "threads", o.threads, o.threads && *o.threads >= 0, "a non-negative integer"),
           check(f, "explore", o.explore, o.explore && *o.explore >= 0 && *o.explore <= 1, "a probability in [0, 1]"),
           check(f, "lr", o.lr, o.lr && *o.lr > 0, "a positive number"),
           check(f, "weight_decay", o.weight_decay, o.weight_decay && *o.weight_decay >= 0, "a non-negative number"),
           check(f, "clip", o.clip, o.clip && *o.clip > 0, "a positive number"),
           check(f, "gamma_free", o.gamma_free, o.gamma_free && *o.gamma_free >= 0, "a non-negative number"),
           check(f, "gamma_danger", o.gamma_danger, o.gamma_danger && *o.gamma_danger >= 0, "a non-negative number"),
           check(f, "gamma_pair", o.gamma_pair, o.gamma_pair && *o.gamma_pair >= 0, "a non-negative number"),
           check(f, "lambda", o.lambda, o.lambda && *o.lambda >= 0, "a non-negative number"),
           check(f, "threshold", o.threshold, o.threshold && std::isfinite(*o.threshold), "a finite number")}) {
    if (!msg.empty()) return bad(msg);
  }
  const std::string env_name = o.env.value_or("car");
  const Env* env = find_env(env_name);
  if (!env) return bad(f + ": key 'env': unknown env '" + env_name + "'");

  TrainConfig cfg;
  cfg.env = env_name;
  cfg.scene = *setting_params(env->spec(), "train", 3, -1);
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
  cfg.threads = o.threads.value_or(0);

  std::error_code ec;
  fs::create_directories(a.out, ec);
  const fs::path log_path = fs::path(a.out) / "train_log.csv";
  std::ofstream log(log_path, std::ios::trunc);
  if (ec || !log) return bad("cannot write to the output directory " + a.out);
  log << "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,relabelled,"
         "admissible_ratio\n";

  Trainer trainer(*env, cfg);
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO) != 0;
  double last_print = -1e9;
  while (!trainer.done()) {
    const TrainLogRow r = trainer.round();
    char line[256];
    std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%.6f,%.3g,%.6f,%.6f,%lld,%.6f\n", r.episode,
                  r.loss.free, r.loss.danger, r.loss.pair, r.loss.total(), r.lr, r.unsafe_rate,
                  r.success_rate, static_cast<long long>(r.relabelled), r.admissible_ratio);
    log << line << std::flush;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!a.quiet && (el - last_print >= (tty ? 0.5 : 10.0) || trainer.done())) {
      last_print = el;
      const double rate = r.episode / std::max(el, 1e-9);
      std::snprintf(line, sizeof line,
                    "episodes %d/%d  %.1f episodes/s  unsafe %.4f  success %.3f  loss %.4f  ETA %.0fs",
                    r.episode, cfg.episodes, rate, r.unsafe_rate, r.success_rate, r.loss.total(),
                    (cfg.episodes - r.episode) / std::max(rate, 1e-9));
      if (tty) std::cerr << "\r" << line << "\033[K" << (trainer.done() ? "\n" : "") << std::flush;
      else std::cerr << line << "\n";
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CamModel model = trainer.model();
  // rollouts use threshold 0; evaluation uses the configured one (the reference's is 0.02)
  model.threshold = static_cast<float>(o.threshold.value_or(0.02));
  model.metadata["arch"] = "cam-gnn";
  model.metadata["seed"] = std::to_string(cfg.seed);
  model.metadata["episodes"] = std::to_string(cfg.episodes);
  model.metadata["camx_version"] = CAMX_VERSION;
  model.metadata["train_wall_s"] = std::to_string(wall);
  const std::string model_path = (fs::path(a.out) / "model.safetensors").string();
  if (auto st = write_safetensors(model_path, cam_model_to_tensors(model)); !st) {
    std::cerr << "camx train: " << st.error().message << "\n";
    return 1;
  }
  std::cout << "trained " << cfg.episodes << " episodes in " << static_cast<long>(wall + 0.5)
            << " s; wrote " << model_path << " and " << log_path.string() << "\n";
  return 0;
}

}  // namespace camx::cli
