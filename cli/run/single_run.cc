#include "cli/run/single_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/run/output.h"
#include "core/input_file.h"
#include "core/output_file.h"
#include "core/scenario.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/single_view.h"

namespace camx::run {

namespace fs = std::filesystem;

RunStatus run_single_eval(const EvalPlan& plan, const RunHooks& hooks, std::string& report) {
  const SingleEval& p = *plan.single;
  const SingleWorld& w = *p.world;
  std::error_code ec;
  fs::create_directories(plan.out, ec);
  if (ec) return bad_input("cannot create the output directory " + plan.out + ": " + ec.message());
  hooks.say("env " + w.name + " (single agent), model " + p.model_path + ", " +
            std::to_string(p.cases) + " trajectories, " + std::to_string(p.options.candidates) +
            " candidates");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SingleEpisode> eps =
      run_single_cases(w, p.model, p.options, p.cases, p.threads);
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
  if (!write_atomic(fs::path(plan.out) / "episodes.csv", ep.str(), err) ||
      !write_atomic(fs::path(plan.out) / "summary.csv", sm.str(), err))
    return failed(err);
  char text[1024];
  std::snprintf(
      text, sizeof text,
      "%s: %lld trajectories, reached %.3f, collision-free %.3f; boundary states %.2f%% of %lld, "
      "leaving the admissible set %.2f%% of boundary states, inadmissible transitions %.2f%% "
      "(%.1f s)\nwrote %s and %s\n",
      w.name.c_str(), static_cast<long long>(total.trajectories), total.reached / n,
      total.collision_free / n, 100 * total.boundary_share(), static_cast<long long>(total.states),
      100 * total.leaving_share(), 100 * total.inadmissible_share(), wall,
      (fs::path(plan.out) / "episodes.csv").c_str(), (fs::path(plan.out) / "summary.csv").c_str());
  report = text;
  return {};
}

RunStatus run_single_maps(const LandscapeRequest& a, const EvalPlan& plan, const RunHooks&,
                          std::string& report) {
  const SingleEval& p = *plan.single;
  const SingleWorld& w = *p.world;
  if (a.x || a.y || a.x_range || a.y_range)
    return bad_input("the maps of " + w.name +
                     " span the positions x, y over the whole map; --x-axis/--y-axis "
                     "and the ranges do not apply");
  if (a.agent != 0) return bad_input(w.name + " has one agent (--agent 0)");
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
  if (!ren) return bad_input(ren.error().message);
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
                static_cast<double>(level), e.steps,
                e.reached ? "goal reached" : "goal not reached");
  lab.title = title;
  lab.subtitle = subtitle + sub;
  render::Scene s(a.width, a.height);
  render::single_maps_scene(maps, w, &e, lab, s);
  render::Image img;
  (*ren)->render(s, img);
  if (Status st = render::write_png(img, a.out); !st) return failed(st.error().message);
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
    if (!write_atomic(*a.csv, text, err)) return failed(err);
  }
  char text[512];
  std::snprintf(text, sizeof text, "wrote %s (%d x %d positions x %d actions in %.0f ms)\n",
                a.out.c_str(), a.grid, a.grid, p.options.candidates,
                std::chrono::duration<double, std::milli>(t1 - t0).count());
  report = text;
  return {};
}

RunStatus run_single_train(const TrainPlan& plan, const RunHooks& hooks, std::string& report) {
  const TrainRequest& a = plan.request;
  const TrainConfig& cfg = plan.config;
  const SingleWorld& w = *plan.world->single;
  if (a.resume)
    return bad_input(
        "--resume: single-agent runs (" + w.name +
        ") take minutes and are not checkpointed for resuming; start over with --force");
  const fs::path out(a.out), log_path = out / "train_log.csv",
                             model_path = out / "model.safetensors",
                             last_path = out / "checkpoint.safetensors";
  if (path_exists(model_path) && !a.force)
    return bad_input(a.out + " already holds a training run (" + model_path.string() +
                     "); pass --force to start over");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return bad_input("cannot write to the output directory " + a.out + ": " + ec.message());
  std::string header_error;
  if (!write_atomic(log_path,
                    "episode,loss_free,loss_danger,loss_pair,loss,lr,unsafe_rate,success_rate,"
                    "val_unsafe_rate,val_success_rate,val_leaving_share,val_best\n",
                    header_error))
    return failed(header_error);
  auto log = LineAppender::open(log_path.string());
  if (!log) return failed(log.error().message);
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
  std::string write_error;
  auto write_model = [&](const fs::path& path, const MlpCam& m) {
    if (auto st = write_safetensors(path.string(), mlp_cam_to_tensors(m)); !st) {
      write_error = st.error().message;
      return false;
    }
    return true;
  };
  const auto t0 = std::chrono::steady_clock::now();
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
    if (Status st = log->append(line); !st) return failed(st.error().message);
    if (r.validation) {
      MlpCam last = trainer.model();
      last.threshold = cfg.threshold;
      if (r.validation->best &&
          !write_model(model_path, described(trainer.best_model(), trainer.best_validation())))
        return failed(write_error);
      if (!write_model(last_path, described(last, r.validation))) return failed(write_error);
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (hooks.status) {
      std::string text =
          train_progress_text(r.episode, cfg.episodes, r.episode / std::max(el, 1e-9),
                              r.unsafe_rate, r.success_rate, r.loss.total(), r.lr);
      if (r.validation) {
        std::snprintf(line, sizeof line, "  | validation unsafe %.4f success %.3f leaving %.4f%s",
                      r.validation->unsafe_rate, r.validation->success_rate,
                      r.validation->leaving_share, r.validation->best ? " (best)" : "");
        text += line;
      }
      hooks.status(text, trainer.done() || r.validation.has_value());
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!trainer.best_validation() &&
      !write_model(model_path, described(trainer.best_model(), std::nullopt)))
    return failed(write_error);
  const auto& b = trainer.best_validation();
  std::ostringstream o;
  o << "trained " << cfg.episodes << " episodes in " << static_cast<long>(wall + 0.5) << " s; "
    << model_path.string();
  if (b)
    o << " is the checkpoint of episode " << b->episode << " (validation safety "
      << 1.0 - b->unsafe_rate << ", success " << b->success_rate << ", leaving " << b->leaving_share
      << ")";
  o << "; log " << log_path.string() << "\n";
  report = o.str();
  return {};
}

}  // namespace camx::run
