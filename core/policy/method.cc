#include "core/policy/method.h"

#include <algorithm>

#include "core/policy/cam.h"
#include "core/policy/ddpg.h"
#include "core/policy/gcbfplus.h"
#include "core/policy/greedy.h"
#include "core/policy/macbf.h"
#include "core/policy/orca.h"
#include "core/policy/potential_field.h"

namespace camx {

namespace {

// the registry: every method, in the order help and messages list them (the first is the
// default)
const std::vector<const Method*>& registry() {
  static const std::vector<const Method*> r = {
      &cam_method(),  &cam_nodecomp_method(), &greedy_method(), &potential_field_method(),
      &orca_method(), &ddpg_method(),         &macbf_method(),
      &gcbfplus_method()};
  return r;
}

}  // namespace

const Method& default_method() { return cam_method(); }

std::span<const Method* const> methods() { return registry(); }

const char* method_names() {
  static const std::string text = [] {
    std::string t;
    const auto& r = registry();
    for (size_t i = 0; i < r.size(); ++i)
      t += std::string(i == 0 ? "" : i + 1 == r.size() ? " or " : ", ") + r[i]->name();
    return t;
  }();
  return text.c_str();
}

Result<const Method*> find_method(const std::string& name) {
  for (const Method* m : registry())
    if (name == m->name()) return m;
  return Error{"unknown method '" + name + "' (expected " + method_names() + ")"};
}

Status Method::applies(const EnvSpec& spec, int agents) const {
  if (auto st = applies(spec); !st) return st;
  if (uses_cam() && agents < spec.cam_min_agents)
    return Error{"a CAM needs at least " + std::to_string(spec.cam_min_agents) + " agents in the " +
                 spec.name + " env, got " + std::to_string(agents) + ": an agent sees its own " +
                 spec.state_kind +
                 " only through its edges to the other agents, so alone its graph is empty and "
                 "phi the same for all of its states (greedy runs with " +
                 std::to_string(agents) + ")"};
  return Ok{};
}

void act_agents(const Env& env, const CamModel* model, const PolicyConfig& config,
                const Episode& ep, const SwarmGraph& graph, int first, int n, uint64_t case_seed,
                int step, PolicyScratch& scratch, float* actions, ActionChoice* choices) {
  const ActInput in{env, model, config, ep, graph, case_seed, step};
  config.method->act(in, first, n, scratch, actions, choices);
}

ActionChoice act_agent(const Env& env, const CamModel* model, const PolicyConfig& config,
                       const Episode& ep, const SwarmGraph& graph, int agent, uint64_t case_seed,
                       int step, PolicyScratch& scratch, float* action) {
  ActionChoice c;
  act_agents(env, model, config, ep, graph, agent, 1, case_seed, step, scratch, action, &c);
  return c;
}

Status model_fits_env(const CamModel& m, const EnvSpec& spec) {
  if (auto st = dims_fit_env(m.env, m.edge_dim, m.action_dim, spec); !st) return st;
  for (const auto& [setting, t] : m.setting_threshold) {
    if (std::find(spec.settings.begin(), spec.settings.end(), setting) != spec.settings.end())
      continue;
    std::string names;
    for (const std::string& n : spec.settings) names += (names.empty() ? "" : ", ") + n;
    return Error{"has metadata key 'threshold." + setting + "', and the " + spec.name +
                 " env has no setting '" + setting + "' (its settings: " + names + ")"};
  }
  return Ok{};
}

Status dims_fit_env(const std::string& env, int edge_dim, int action_dim, const EnvSpec& spec) {
  if (env == spec.name && edge_dim == spec.edge_dim && action_dim == spec.action_dim) return Ok{};
  return Error{"was trained for env '" + env + "' (edge_dim " + std::to_string(edge_dim) +
               ", action_dim " + std::to_string(action_dim) + "), not for '" + spec.name +
               "' (edge_dim " + std::to_string(spec.edge_dim) + ", action_dim " +
               std::to_string(spec.action_dim) + ")"};
}

}  // namespace camx
