#include "core/policy/baseline_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/nn/cam_model.h"
#include "core/policy/nominal.h"

namespace camx {

namespace {

// the tensors of one network in its flat parameter order (RlNetParams::visit)
std::vector<TensorSpec> net_tensors(const std::string& p, int H, int K, int E, int action_in,
                                    int out, bool pool) {
  std::vector<TensorSpec> s;
  push_mlp(s, p + ".embed", 3, H, H);
  push_mlp(s, p + ".edge_embed", E, H, H);
  for (int k = 0; k < K; ++k) {
    push_mlp(s, p + ".convs." + std::to_string(k) + ".fx", H, H, H);
    push_mlp(s, p + ".edge_mlps." + std::to_string(k), 2 * H, H, H);
  }
  push_mlp(s, p + ".head", H * (pool ? 2 : 1) + action_in, H, out);
  return s;
}

// the two networks' shapes, as the method gives them
struct Shapes {
  int actor_out, critic_in;
  bool squash, pool;
};
Shapes shapes_of(const LearnedMethod& m, int A) {
  return Shapes{A, m.second_reads_action() ? A : 0, m.actor_squashes(), m.second_pools()};
}

void put_net(TensorFile& f, const std::string& prefix, const RlNetParams<float>& p) {
  const auto specs =
      net_tensors(prefix, p.hidden, p.layers, p.edge_dim, p.action_in, p.out, p.pool);
  size_t k = 0;
  p.for_each([&](const auto& a) {
    Tensor t{"F32", specs[k].shape, {}, {}};
    t.data.assign(a.data(), a.data() + a.size());
    f.tensors[specs[k++].key] = std::move(t);
  });
}

RlNetParams<float> get_net(const TensorFile& f, const std::string& prefix, int H, int K, int E,
                           int action_in, int out, bool squash, bool pool) {
  RlNetParams<float> p = make_random_rl_net(H, K, E, action_in, out, squash, 0, pool);
  const auto specs = net_tensors(prefix, H, K, E, action_in, out, pool);
  size_t k = 0;
  p.for_each([&](auto& a) {
    const Tensor& t = f.tensors.at(specs[k++].key);
    std::copy(t.data.begin(), t.data.end(), a.data());
  });
  return p;
}

// metadata 'residual' (a finite number in [0, 4]), else the method's own
Result<float> parse_residual(const TensorFile& f, const std::string& path,
                             const LearnedMethod& method) {
  auto it = f.metadata.find("residual");
  if (it == f.metadata.end()) return method.residual_scale();
  char* end = nullptr;
  const float r = std::strtof(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || !std::isfinite(r) || r < 0 || r > 4)
    return Error{path + ": metadata key 'residual' is '" + it->second +
                 "', expected a number in [0, 4] (the actor's scale on the nominal action; 0: "
                 "the action is the actor's)"};
  return r;
}

}  // namespace

BaselineModel make_random_baseline(const LearnedMethod& method, const EnvSpec& spec, int hidden,
                                   int layers, uint64_t seed) {
  BaselineModel m;
  m.method = &method;
  m.env = spec.name;
  m.hidden = hidden;
  m.layers = layers;
  m.edge_dim = spec.edge_dim;
  m.action_dim = spec.action_dim;
  m.residual = method.residual_scale();
  const Shapes s = shapes_of(method, spec.action_dim);
  m.actor = make_random_rl_net(hidden, layers, spec.edge_dim, 0, s.actor_out, s.squash, seed);
  m.critic = make_random_rl_net(hidden, layers, spec.edge_dim, s.critic_in, 1, false,
                                seed ^ 0x9e3779b97f4a7c15ull, s.pool);
  return m;
}

TensorFile baseline_model_to_tensors(const BaselineModel& m) {
  TensorFile f;
  put_net(f, "actor", m.actor);
  put_net(f, m.second(), m.critic);
  f.metadata = m.metadata;
  f.metadata["method"] = m.method->name();
  f.metadata["env"] = m.env;
  f.metadata["hidden"] = std::to_string(m.hidden);
  f.metadata["layers"] = std::to_string(m.layers);
  f.metadata["edge_dim"] = std::to_string(m.edge_dim);
  f.metadata["action_dim"] = std::to_string(m.action_dim);
  // only away from the method's own, so the files of the methods' defaults keep their bytes
  if (m.residual != m.method->residual_scale()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", m.residual);
    f.metadata["residual"] = buf;
  } else {
    f.metadata.erase("residual");
  }
  return f;
}

Result<BaselineModel> baseline_model_from_tensors(const TensorFile& f, const std::string& path) {
  BaselineModel m;
  auto method = f.metadata.find("method");
  if (method == f.metadata.end())
    return Error{path +
                 ": metadata key 'method' is missing (expected " + learned_method_names() +
                 ": a learned baseline's model; CAM files are for the cam methods)"};
  m.method = find_learned_method(method->second);
  if (!m.method)
    return Error{path + ": metadata key 'method' is '" + method->second +
                 "', expected " + learned_method_names()};
  auto n = parse_net_sizes(f, path);
  if (!n) return n.error();
  if (n->layers > 16)
    return Error{path + ": metadata key 'layers' is " + std::to_string(n->layers) +
                 ", expected at most 16"};
  auto env = f.metadata.find("env");
  if (env == f.metadata.end() || env->second.empty())
    return Error{path + ": metadata key 'env' is missing (expected the environment name)"};
  m.env = env->second;
  m.hidden = n->hidden;
  m.layers = n->layers;
  m.edge_dim = n->edge_dim;
  m.action_dim = n->action_dim;
  m.metadata = f.metadata;
  auto residual = parse_residual(f, path, *m.method);
  if (!residual) return residual.error();
  m.residual = *residual;
  const Shapes s = shapes_of(*m.method, m.action_dim);
  std::vector<TensorSpec> specs =
      net_tensors("actor", m.hidden, m.layers, m.edge_dim, 0, s.actor_out, false);
  const auto second =
      net_tensors(m.second(), m.hidden, m.layers, m.edge_dim, s.critic_in, 1, s.pool);
  specs.insert(specs.end(), second.begin(), second.end());
  if (auto st = check_tensor_set(f, path, specs, std::string(m.method->name()) + " model"); !st)
    return st.error();
  m.actor = get_net(f, "actor", m.hidden, m.layers, m.edge_dim, 0, s.actor_out, s.squash, false);
  m.critic = get_net(f, m.second(), m.hidden, m.layers, m.edge_dim, s.critic_in, 1, false, s.pool);
  return m;
}

Result<BaselineModel> load_baseline_model(const std::string& path) {
  auto file = read_safetensors(path);
  if (!file) return file.error();
  return baseline_model_from_tensors(*file, path);
}

Status baseline_fits(const BaselineModel& m, const Method& method, const EnvSpec& spec) {
  if (m.method != &method)
    return Error{std::string("is a ") + m.method->name() + " model (metadata 'method'), not " +
                 method.name()};
  return dims_fit_env(m.env, m.edge_dim, m.action_dim, spec);
}

void baseline_actions(const Env& env, const BaselineModel& m, const Episode& ep,
                      const SwarmGraph& g, int first, int n, float* actions,
                      const float* nominal) {
  const GraphBatch batch = goal_batch(env, ep, g, first, n);
  const MatT<float> y = rl_forward(m.actor, batch);
  const int A = m.action_dim;
  const float scale = m.residual;
  std::vector<float> own(A, 0.0f);
  for (int b = 0; b < n; ++b) {
    const float* u = nominal ? nominal + static_cast<size_t>(b) * A : own.data();
    if (scale > 0 && !nominal) nominal_action(env, ep, first + b, own.data());
    for (int c = 0; c < A; ++c)
      actions[static_cast<size_t>(b) * A + c] = actor_action(y(b, c), u[c], scale);
  }
}

}  // namespace camx
