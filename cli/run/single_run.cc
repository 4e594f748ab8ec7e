#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/run/eval_plan.h"
#include "cli/run/eval_run.h"
#include "cli/run/landscape_run.h"
#include "cli/run/output.h"
#include "core/io/dir_lock.h"
#include "core/io/input_file.h"
#include "core/io/output_file.h"
#include "core/io/scenario.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/single_view.h"

namespace camx::run {

namespace fs = std::filesystem;

RunStatus SingleEval::run(const EvalPlan& plan, const RunHooks& hooks, EvalOutcome& outcome) const {
  const SingleEval& p = *this;
  std::string& report = outcome.report;
  const SingleWorld& w = *p.world;
  std::error_code ec;
  fs::create_directories(plan.out, ec);
  if (ec) return bad_input("cannot create the output directory " + plan.out + ": " + ec.message());
  auto lock = DirLock::acquire(plan.out, "camx eval");
  if (!lock) return bad_input(lock.error().message);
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
  {
    std::istringstream rows(ep.str());
    auto t = csv_table(rows, (fs::path(plan.out) / "episodes.csv").string());
    if (!t) return failed(t.error().message);
    outcome.single_episodes = std::move(*t);
  }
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

RunStatus SingleEval::maps(const LandscapeRequest& a, const EvalPlan&, const RunHooks&,
                           std::string& report) {
  const SingleEval& p = *this;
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

}  // namespace camx::run
