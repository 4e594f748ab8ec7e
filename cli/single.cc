#include "cli/single.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/common.h"
#include "core/scenario.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/single_view.h"

namespace camx::cli {

namespace {

namespace fs = std::filesystem;

int bad(const std::string& who, const std::string& msg) {
  std::cerr << "camx " << who << ": " << msg << "\n";
  return 2;
}

// the world's name as file names write it: dubins-single => dubins_single
std::string file_stem(const SingleWorld& w) {
  std::string name = w.name;
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

}  // namespace

const SingleWorld* single_world_of(const EvalArgs& a) {
  auto o = merged_options(a);
  return o && o->env ? find_single_world(*o->env) : nullptr;
}

Result<SinglePlan> plan_single(const EvalArgs& a, const SingleWorld& w) {
  auto merged = merged_options(a);
  if (!merged) return merged.error();
  const EvalOptions& o = *merged;
  const std::string where = a.scenario ? *a.scenario + ": " : "";
  // the swarm keys have no meaning here: refuse them rather than ignore them
  const std::pair<const char*, bool> swarm_keys[] = {
      {"setting", o.setting.has_value()}, {"agents", o.agents.has_value()},
      {"obstacles", o.obstacles.has_value()}, {"size", o.size.has_value()},
      {"density", o.density.has_value()}, {"video", o.video.has_value()},
      {"video_case", o.video_case.has_value()}};
  for (const auto& [key, set] : swarm_keys)
    if (set)
      return Error{where + "key '" + key + "': the single-agent world " + w.name +
                   " has one agent, a fixed map and no video (camx landscape draws its maps)"};
  if (o.method && *o.method != "cam")
    return Error{where + "key 'method': the single-agent world " + w.name +
                 " runs its MLP CAM only (method cam), got '" + *o.method + "'"};
  SinglePlan p;
  p.world = &w;
  p.cases = o.cases.value_or(100);
  p.threads = o.threads.value_or(0);
  p.options.candidates = o.candidates.value_or(2000);
  p.options.max_steps = o.max_steps.value_or(256);
  p.options.seed = o.seed.value_or(0);
  p.options.invariance = true;
  if (p.cases <= 0) return Error{"--cases must be a positive integer, got " + std::to_string(p.cases)};
  if (p.options.candidates <= 0 || p.options.candidates > 1000000)
    return Error{"--candidates must be in [1, 1000000], got " + std::to_string(p.options.candidates)};
  if (p.options.max_steps <= 0)
    return Error{"--max-steps must be a positive integer, got " + std::to_string(p.options.max_steps)};
  if (p.threads < 0) return Error{"--threads must be >= 0, got " + std::to_string(p.threads)};
  const bool is_default = !o.model;
  p.model_path = o.model.value_or("scenarios/models/" + file_stem(w) + ".safetensors");
  if (is_default && !fs::exists(p.model_path))
    return Error{"the default model " + p.model_path + " is not there (it comes from `camx train " +
                 "scenarios/train_" + file_stem(w) + ".yaml`); pass --model PATH"};
  auto m = load_mlp_cam(p.model_path);
  if (!m) return m.error();
  if (m->env != w.name)
    return Error{p.model_path + ": the model was trained for env '" + m->env + "', not '" + w.name + "'"};
  if (m->p.input_dim != w.feature_dim || m->p.action_dim != w.action_dim)
    return Error{p.model_path + ": input_dim " + std::to_string(m->p.input_dim) + " / action_dim " +
                 std::to_string(m->p.action_dim) + " do not match env '" + w.name + "' (" +
                 std::to_string(w.feature_dim) + " / " + std::to_string(w.action_dim) + ")"};
  p.model = std::move(*m);
  if (o.threshold && !std::isfinite(*o.threshold)) return Error{"--threshold must be a finite number"};
  if (o.threshold) p.model.threshold = static_cast<float>(*o.threshold);
  p.options.threshold = p.model.threshold;
  p.out = o.out.value_or("runs/eval-" + w.name);
  return p;
}

int run_single_eval(const EvalArgs& a, const SingleWorld& w) {
  auto planned = plan_single(a, w);
  if (!planned) return bad("eval", planned.error().message);
  const SinglePlan& p = *planned;
  std::error_code ec;
  fs::create_directories(p.out, ec);
  if (ec) return bad("eval", "cannot create the output directory " + p.out + ": " + ec.message());
  if (!a.quiet)
    std::cerr << "camx eval: env " << w.name << " (single agent), model " << p.model_path << ", "
              << p.cases << " trajectories, " << p.options.candidates << " candidates\n";
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SingleEpisode> eps = run_single_cases(w, p.model, p.options, p.cases, p.threads);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream ep;
  ep << "env,case,start_x,start_y,steps,reached,collisions,boundary_states,leaving_states,"
        "inadmissible_transitions,infeasible_states\n";
  InvarianceStats total;
  for (size_t k = 0; k < eps.size(); ++k) {
    InvarianceStats one;
    one.add(eps[k]);
    total.add(eps[k]);
    ep << w.name << ',' << k << ',' << fmt6(eps[k].state(0)[0]) << ',' << fmt6(eps[k].state(0)[1])
       << ',' << eps[k].steps << ',' << (eps[k].reached ? 1 : 0) << ',' << one.collisions << ','
       << one.boundary << ',' << one.leaving << ',' << one.inadmissible << ',' << one.infeasible
       << '\n';
  }
  const double n = static_cast<double>(total.trajectories);
  std::ostringstream sm;
  sm << "env,trajectories,reached_rate,collision_free_rate,states,collisions,boundary_share,"
        "leaving_share,inadmissible_share,infeasible_share\n"
     << w.name << ',' << total.trajectories << ',' << fmt6(total.reached / n) << ','
     << fmt6(total.collision_free / n) << ',' << total.states << ',' << total.collisions << ','
     << fmt6(total.boundary_share()) << ',' << fmt6(total.leaving_share()) << ','
     << fmt6(total.inadmissible_share()) << ','
     << fmt6(total.states ? static_cast<double>(total.infeasible) / total.states : 0.0) << '\n';
  std::string err;
  if (!write_atomic(fs::path(p.out) / "episodes.csv", ep.str(), err) ||
      !write_atomic(fs::path(p.out) / "summary.csv", sm.str(), err)) {
    std::cerr << "camx eval: " << err << "\n";
    return 1;
  }
  std::printf(
      "%s: %lld trajectories, reached %.3f, collision-free %.3f; boundary states %.2f%% of %lld, "
      "leaving the admissible set %.2f%% of boundary states, inadmissible transitions %.2f%% "
      "(%.1f s)\nwrote %s and %s\n",
      w.name.c_str(), static_cast<long long>(total.trajectories), total.reached / n,
      total.collision_free / n, 100 * total.boundary_share(), static_cast<long long>(total.states),
      100 * total.leaving_share(), 100 * total.inadmissible_share(), wall,
      (fs::path(p.out) / "episodes.csv").c_str(), (fs::path(p.out) / "summary.csv").c_str());
  return 0;
}

int run_single_maps(const LandscapeArgs& a, const SingleWorld& w) {
  if (a.x || a.y || a.x_range || a.y_range)
    return bad("landscape", "the maps of " + w.name +
                                " span the positions x, y over the whole map; --x-axis/--y-axis "
                                "and the ranges do not apply");
  if (a.agent != 0) return bad("landscape", w.name + " has one agent (--agent 0)");
  EvalArgs ea;
  ea.scenario = a.scenario;
  ea.flags.cases = a.case_index + 1;
  auto planned = plan_single(ea, w);
  if (!planned) return bad("landscape", planned.error().message);
  const SinglePlan& p = *planned;
  // the trajectory of the case, and the state whose other variables the maps fix
  Stream rng(p.options.seed, static_cast<uint64_t>(a.case_index), 0, 0, StreamPurpose::kScene);
  float start[8];
  w.evaluation_start(rng, start);
  const SingleEpisode e =
      run_single_episode(w, p.model, start, w.goal, p.options, static_cast<uint64_t>(a.case_index));
  const int step = std::min(a.step_given ? a.step : e.steps / 2, e.steps);
  const float level = a.level_given ? a.level : p.model.threshold;
  const auto t0 = std::chrono::steady_clock::now();
  MlpCam model = p.model;
  model.threshold = level;
  const SingleMaps maps =
      single_maps(w, model, e.state(step), a.grid, p.options.candidates, p.options.seed, p.threads);
  const auto t1 = std::chrono::steady_clock::now();
  auto ren = render::Renderer::create(a.width, a.height, 4);
  if (!ren) return bad("landscape", ren.error().message);
  render::SingleMapsLabels lab;
  lab.threshold = level;
  char title[200], sub[320];
  std::snprintf(title, sizeof title, "%s CAM over the positions, case %d", w.name.c_str(),
                a.case_index);
  std::string fixed;
  for (int v = 2; v < w.state_dim; ++v) {
    char b[64];
    std::snprintf(b, sizeof b, "%s%s = %.2f", fixed.empty() ? "" : ", ", w.state_names[v].c_str(),
                  static_cast<double>(e.state(step)[v]));
    fixed += b;
  }
  // the fixed state variables (the dubins' speed and heading), then the figure's facts
  std::string subtitle;
  if (!fixed.empty()) subtitle = fixed + " (the state at step " + std::to_string(step) + "); ";
  std::snprintf(sub, sizeof sub,
                "%d candidate actions per position, %d x %d grid; admissible: \xcf\x86 > %g "
                "(red: max \xcf\x86 = %g); trajectory of %d steps, %s",
                p.options.candidates, a.grid, a.grid, static_cast<double>(level),
                static_cast<double>(level), e.steps, e.reached ? "goal reached" : "goal not reached");
  lab.title = title;
  lab.subtitle = subtitle + sub;
  render::Scene s(a.width, a.height);
  render::single_maps_scene(maps, w, &e, lab, s);
  render::Image img;
  (*ren)->render(s, img);
  if (Status st = render::write_png(img, a.out); !st) {
    std::cerr << "camx landscape: " << st.error().message << "\n";
    return 1;
  }
  if (a.csv) {
    std::string text = "x,y,max_phi,min_phi,admissible_fraction\n", err;
    char row[128];
    const float cell = (maps.x1 - maps.x0) / std::max(1, maps.nx - 1);
    for (int r = 0; r < maps.ny; ++r)
      for (int c = 0; c < maps.nx; ++c) {
        const size_t i = static_cast<size_t>(r) * maps.nx + c;
        std::snprintf(row, sizeof row, "%.6f,%.6f,%.6f,%.6f,%.6f\n", maps.x0 + c * cell,
                      maps.y0 + r * cell, maps.max_phi[i], maps.min_phi[i], maps.admissible[i]);
        text += row;
      }
    if (!write_atomic(*a.csv, text, err)) {
      std::cerr << "camx landscape: " << err << "\n";
      return 1;
    }
  }
  std::printf("wrote %s (%d x %d positions x %d actions in %.0f ms)\n", a.out.c_str(), a.grid,
              a.grid, p.options.candidates,
              std::chrono::duration<double, std::milli>(t1 - t0).count());
  return 0;
}

int run_single_train(const TrainArgs& a, const TrainConfig& cfg, const SingleWorld& w) {
  const std::string who = "train";
  if (a.resume)
    return bad(who, "--resume: single-agent runs (" + w.name +
                        ") take minutes and are not checkpointed for resuming; start over with --force");
  const fs::path out(a.out), log_path = out / "train_log.csv", model_path = out / "model.safetensors",
      last_path = out / "checkpoint.safetensors";
  if (fs::exists(model_path) && !a.force)
    return bad(who, a.out + " already holds a training run (" + model_path.string() +
                        "); pass --force to start over");
  std::error_code ec;
  fs::create_directories(out, ec);
  std::ofstream log(log_path, std::ios::trunc);
  if (ec || !log) return bad(who, "cannot write to the output directory " + a.out);
  log << "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,"
         "val_unsafe_rate,val_success_rate,val_leaving_share,val_best\n";
  SingleTrainer trainer(w, cfg);
  auto described = [&](MlpCam m, const std::optional<SingleValidation>& v) {
    m.metadata["arch"] = "cam-mlp";
    m.metadata["seed"] = std::to_string(cfg.seed);
    m.metadata["episodes"] = std::to_string(cfg.episodes);
    m.metadata["camx_version"] = CAMX_VERSION;
    if (v) {
      m.metadata["validation_episode"] = std::to_string(v->episode);
      m.metadata["validation_safety_rate"] = std::to_string(1.0 - v->unsafe_rate);
      m.metadata["validation_success_rate"] = std::to_string(v->success_rate);
      m.metadata["validation_leaving_share"] = std::to_string(v->leaving_share);
    }
    return m;
  };
  auto write_model = [&](const fs::path& path, const MlpCam& m) {
    if (auto st = write_safetensors(path.string(), mlp_cam_to_tensors(m)); !st) {
      std::cerr << "camx train: " << st.error().message << "\n";
      return false;
    }
    return true;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO) != 0;
  double last_print = -1e9;
  while (!trainer.done()) {
    const SingleTrainer::Round r = trainer.round();
    char line[320];
    int len = std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%.6f,%.6f,%.3g,%.6f,%.6f,", r.episode,
                            r.loss.free, r.loss.danger, r.loss.pair, r.loss.total(), r.lr,
                            r.unsafe_rate, r.success_rate);
    if (r.validation)
      std::snprintf(line + len, sizeof line - len, "%.6f,%.6f,%.6f,%d\n", r.validation->unsafe_rate,
                    r.validation->success_rate, r.validation->leaving_share,
                    r.validation->best ? 1 : 0);
    else
      std::snprintf(line + len, sizeof line - len, ",,,\n");
    log << line << std::flush;
    if (r.validation) {
      MlpCam last = trainer.model();
      last.threshold = cfg.threshold;
      if (r.validation->best &&
          !write_model(model_path, described(trainer.best_model(), trainer.best_validation())))
        return 1;
      if (!write_model(last_path, described(last, r.validation))) return 1;
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!a.quiet && (el - last_print >= (tty ? 0.5 : 10.0) || trainer.done() || r.validation)) {
      last_print = el;
      std::string text = train_progress_text(r.episode, cfg.episodes, r.episode / std::max(el, 1e-9),
                                             r.unsafe_rate, r.success_rate, r.loss.total(), r.lr);
      if (r.validation) {
        std::snprintf(line, sizeof line, "  | validation unsafe %.4f success %.3f leaving %.4f%s",
                      r.validation->unsafe_rate, r.validation->success_rate,
                      r.validation->leaving_share, r.validation->best ? " (best)" : "");
        text += line;
      }
      print_train_progress(text, tty, trainer.done() || r.validation.has_value());
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!trainer.best_validation() && !write_model(model_path, described(trainer.best_model(), std::nullopt)))
    return 1;
  const auto& b = trainer.best_validation();
  std::cout << "trained " << cfg.episodes << " episodes in " << static_cast<long>(wall + 0.5)
            << " s; " << model_path.string();
  if (b)
    std::cout << " is the checkpoint of episode " << b->episode << " (validation safety "
              << 1.0 - b->unsafe_rate << ", success " << b->success_rate << ", leaving "
              << b->leaving_share << ")";
  std::cout << "; log " << log_path.string() << "\n";
  return 0;
}

}  // namespace camx::cli
