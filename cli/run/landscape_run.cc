#include "cli/run/landscape_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli/run/eval_run.h"
#include "cli/run/output.h"
#include "core/policy/landscape.h"
#include "render/landscape_view.h"
#include "render/plot.h"

namespace camx::run {

namespace {

// "a3", built by appending (GCC 12 warns falsely about "a" + std::to_string(i))
std::string action_index_name(int i) {
  std::string s = "a";
  s += std::to_string(i);
  return s;
}

// an axis by name: an action ("turn" or "a0") or a state variable ("theta"), with its default
// range (actions over [-1, 1]; state offsets of +-pi for angles, +-0.5 otherwise)
Result<LandscapeAxis> axis_named(const EnvSpec& spec, const std::string& name) {
  LandscapeAxis ax;
  ax.name = name;
  for (int i = 0; i < spec.action_dim; ++i)
    if (name == action_index_name(i) ||
        (i < static_cast<int>(spec.action_names.size()) && name == spec.action_names[i])) {
      ax.action = true;
      ax.index = i;
      return ax;
    }
  for (int i = 0; i < static_cast<int>(spec.state_names.size()); ++i)
    if (name == spec.state_names[i]) {
      ax.action = false;
      ax.index = i;
      ax.hi = spec.state_reach.empty() ? 0.5f : spec.state_reach.at(i);
      ax.lo = -ax.hi;
      return ax;
    }
  std::string names;
  for (int i = 0; i < spec.action_dim; ++i)
    names += (names.empty() ? "" : ", ") + (i < static_cast<int>(spec.action_names.size())
                                                ? spec.action_names[i]
                                                : action_index_name(i));
  for (const auto& n : spec.state_names) names += ", " + n;
  return Error{"'" + name + "' is not an action or state variable of env '" + spec.name + "' (" +
               names + ")"};
}

std::string axis_label(const LandscapeAxis& ax) {
  return ax.action ? ax.name + " (action)" : ax.name + " offset";
}

}  // namespace

namespace {

// the request's axes and ranges, the agent and case => the landscape's spec, else what is wrong
Result<LandscapeSpec> landscape_spec(const LandscapeRequest& a, const SwarmEval& sw) {
  const EnvSpec& spec = sw.env->spec();
  LandscapeSpec ls;
  auto xa = axis_named(spec, a.x.value_or(spec.action_names.empty() ? "a0" : spec.action_names[0]));
  if (!xa) return Error{"--x-axis: " + xa.error().message};
  std::string ydefault =
      spec.action_dim >= 2
          ? (spec.action_names.size() > 1 ? spec.action_names[1] : action_index_name(1))
      : spec.state_dim > spec.pos_dim ? spec.state_names.at(spec.pos_dim)
                                      : "";
  auto ya = axis_named(spec, a.y.value_or(ydefault));
  if (!ya) return Error{"--y-axis: " + ya.error().message};
  ls.x = *xa;
  ls.y = *ya;
  if (a.x_range) std::tie(ls.x.lo, ls.x.hi) = *a.x_range;
  if (a.y_range) std::tie(ls.y.lo, ls.y.hi) = *a.y_range;
  ls.nx = ls.ny = a.grid;
  ls.agent = a.agent;
  ls.action.assign(spec.action_dim, 0.0f);
  ls.decompose = a.decompose && sw.config.policy.method->decomposes();
  ls.limits = sw.config.policy.limits;
  ls.case_seed = sw.config.seed + static_cast<uint64_t>(a.case_index);
  if (a.agent >= sw.config.scene.agents)
    return Error{"--agent " + std::to_string(a.agent) + " is not in the scene (" +
                 std::to_string(sw.config.scene.agents) + " agents)"};
  return ls;
}

// the figure of a landscape at the request's size => img, else why not
Status draw_landscape(const LandscapeRequest& a, const SwarmEval& sw, const LandscapeSpec& ls,
                      const Landscape& landscape, int state, render::Image& img) {
  const EnvSpec& spec = sw.env->spec();
  const Landscape* land = &landscape;
  auto ren = render::Renderer::create(a.width, a.height, 4);
  if (!ren) return ren.error();
  render::LandscapeLabels lab;
  lab.level = a.level;
  char title[256], sub[256];
  std::snprintf(title, sizeof title, "%s CAM landscape: agent %d at step %d", spec.name.c_str(),
                a.agent, state);
  std::snprintf(
      sub, sizeof sub,
      "%s, %d agents, case %d (seed %llu); %d edges, min over %d subgraph%s; %d x %d grid; "
      "admissible: \xcf\x86 > %g",
      sw.setting.c_str(), sw.config.scene.agents, a.case_index,
      static_cast<unsigned long long>(ls.case_seed), land->edges, land->subgraphs,
      land->subgraphs == 1 ? "" : "s", land->nx, land->ny, static_cast<double>(sw.cam.threshold));
  lab.title = title;
  lab.subtitle = sub;
  lab.xlabel = axis_label(ls.x);
  lab.ylabel = axis_label(ls.y);
  render::Scene s(a.width, a.height);
  render::landscape_scene(*land, lab, **ren, s);
  (*ren)->render(s, img);
  return Ok{};
}

// the grid as CSV rows (x, y, phi)
Status write_landscape_csv(const std::string& path, const LandscapeSpec& ls,
                           const Landscape& landscape) {
  const Landscape* land = &landscape;
  std::string text = ls.x.name + "," + ls.y.name + ",phi\n", err;
  char row[96];
  for (int j = 0; j < land->ny; ++j)
    for (int i = 0; i < land->nx; ++i) {
      std::snprintf(row, sizeof row, "%.6f,%.6f,%.6f\n", land->xs[i], land->ys[j],
                    land->phi[static_cast<size_t>(j) * land->nx + i]);
      text += row;
    }
  if (!write_atomic(path, text, err)) return Error{err};
  return Ok{};
}

}  // namespace

RunStatus run_landscape(const LandscapeRequest& a, const RunHooks& hooks, std::string& report) {
  if (a.grid < 2 || a.grid > 2001)
    return bad_input("--grid must be in [2, 2001], got " + std::to_string(a.grid));
  if (a.step < 0 || a.agent < 0 || a.case_index < 0)
    return bad_input("--case, --step and --agent must be >= 0");
  if (Status st = render::check_figure_size(a.width, a.height); !st)
    return bad_input(st.error().message);
  if (const std::string e = output_is_input("--out", a.out, {{"scenario", a.scenario}}); !e.empty())
    return bad_input(e);
  EvalRequest ea;
  ea.scenario = a.scenario;
  ea.flags.cases = a.case_index + 1;
  auto planned = plan_eval(ea);
  if (!planned) return bad_input(planned.error().message);
  return planned->world->maps(a, *planned, hooks, report);
}

RunStatus SwarmEval::maps(const LandscapeRequest& a, const EvalPlan& plan, const RunHooks& hooks,
                          std::string& report) {
  SwarmEval& sw = *this;
  if (!sw.cam_model())
    return bad_input(a.scenario + ": the method '" + sw.method + "' has no CAM to draw");
  auto spec_or = landscape_spec(a, sw);
  if (!spec_or) return bad_input(spec_or.error().message);
  LandscapeSpec& ls = *spec_or;

  // the state at the step: the episode run to it (or its last state, if it ends before)
  sw.config.max_steps = std::max(1, a.step);
  auto trace = record_case(plan, a.case_index);
  if (!trace) return bad_input(trace.error().message);
  const EpisodeTrace& t = trace->trace;
  const int state = std::min(a.step, t.states() - 1);
  if (state < a.step)
    hooks.say("the episode ends at step " + std::to_string(state) + "; drawing that state");
  auto scene = sw.env->make_scene(sw.config.scene, ls.case_seed);
  if (!scene) return bad_input(scene.error().message);
  Episode ep = std::move(*scene);
  std::copy_n(t.state.begin() + static_cast<ptrdiff_t>(state) * t.state_dim * t.n_agents,
              static_cast<size_t>(t.state_dim) * t.n_agents, ep.state.begin());
  ls.step = state;

  const auto t0 = std::chrono::steady_clock::now();
  auto land = cam_landscape(*sw.env, sw.cam, ep, ls);
  if (!land) return bad_input(land.error().message);
  const auto t1 = std::chrono::steady_clock::now();

  render::Image img;
  if (Status st = draw_landscape(a, sw, ls, *land, state, img); !st)
    return bad_input(st.error().message);
  const auto t2 = std::chrono::steady_clock::now();
  if (Status st = render::write_png(img, a.out); !st) return failed(st.error().message);
  if (a.csv)
    if (Status st = write_landscape_csv(*a.csv, ls, *land); !st) return failed(st.error().message);
  const double ms_phi = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double ms_draw = std::chrono::duration<double, std::milli>(t2 - t1).count();
  char text[512];
  std::snprintf(
      text, sizeof text,
      "wrote %s (phi in [%.3f, %.3f], %d subgraphs; %d actions scored in %.0f ms, drawn in %.0f "
      "ms)\n",
      a.out.c_str(), land->min, land->max, land->subgraphs, land->nx * land->ny, ms_phi, ms_draw);
  report = text;
  return {};
}

}  // namespace camx::run
