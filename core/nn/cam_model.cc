#include "core/nn/cam_model.h"

#include <cmath>
#include <cstdlib>

#include "core/base/rng.h"

namespace camx {

namespace {

const char* kAgentType = "agent__a_near_a__agent";
const char* kObstacleType = "obstacle__o_near_a__agent";

std::string shape_str(const std::vector<int64_t>& s) {
  std::string r = "[";
  for (size_t i = 0; i < s.size(); ++i) r += (i ? ", " : "") + std::to_string(s[i]);
  return r + "]";
}

std::string fx_prefix(int k, const char* type) {
  return "convs." + std::to_string(k) + ".convs." + type + ".fx";
}

// every tensor the network needs, in the reference layout
std::vector<TensorSpec> expected_tensors(int H, int K, int E, int A) {
  std::vector<TensorSpec> specs;
  push_mlp(specs, "embed", 3, H, H);
  push_mlp(specs, "edge_embed", E, H, H);
  for (int k = 0; k < K; ++k) {
    push_mlp(specs, fx_prefix(k, kAgentType), H, H, H);
    push_mlp(specs, fx_prefix(k, kObstacleType), H, H, H);
    push_mlp(specs, "edge_mlps." + std::to_string(k), 2 * H, H, H);
  }
  push_mlp(specs, "field", H + A, H, 1);
  return specs;
}

void fill_linear(Linear& l, const Tensor& w, const Tensor& b) {
  l.w = Eigen::Map<const MatR>(w.data.data(), w.shape[0], w.shape[1]);
  l.b = Eigen::Map<const VecF>(b.data.data(), w.shape[0]);
}

void fill_mlp(Mlp2& m, const TensorFile& f, const std::string& prefix) {
  fill_linear(m.l0, f.tensors.at(prefix + ".0.weight"), f.tensors.at(prefix + ".0.bias"));
  fill_linear(m.l2, f.tensors.at(prefix + ".2.weight"), f.tensors.at(prefix + ".2.bias"));
}

void put_linear(TensorFile& f, const std::string& prefix, const Linear& l) {
  Tensor w{"F32", {l.out(), l.in()}, {}, {}};
  w.data.assign(l.w.data(), l.w.data() + l.w.size());
  Tensor b{"F32", {l.out()}, {}, {}};
  b.data.assign(l.b.data(), l.b.data() + l.b.size());
  f.tensors[prefix + ".weight"] = std::move(w);
  f.tensors[prefix + ".bias"] = std::move(b);
}

void put_mlp(TensorFile& f, const std::string& prefix, const Mlp2& m) {
  put_linear(f, prefix + ".0", m.l0);
  put_linear(f, prefix + ".2", m.l2);
}

void transpose_once(Linear& l) { l.wt = l.w.transpose(); }

}  // namespace

void push_mlp(std::vector<TensorSpec>& specs, const std::string& prefix, int in, int hid, int out) {
  specs.push_back({prefix + ".0.weight", {hid, in}});
  specs.push_back({prefix + ".0.bias", {hid}});
  specs.push_back({prefix + ".2.weight", {out, hid}});
  specs.push_back({prefix + ".2.bias", {out}});
}

Result<int> parse_positive_int(const TensorFile& f, const std::string& path,
                               const std::string& key) {
  auto it = f.metadata.find(key);
  if (it == f.metadata.end()) {
    return Error{path + ": metadata key '" + key + "' is missing (expected a positive integer)"};
  }
  char* end = nullptr;
  long v = std::strtol(it->second.c_str(), &end, 10);
  if (it->second.empty() || *end != '\0' || v <= 0 || v > 65536) {
    return Error{path + ": metadata key '" + key + "' is '" + it->second +
                 "', expected a positive integer"};
  }
  return static_cast<int>(v);
}

Result<NetSizes> parse_net_sizes(const TensorFile& f, const std::string& path) {
  NetSizes n;
  for (auto [key, dst] : {std::pair{"hidden", &n.hidden},
                          {"layers", &n.layers},
                          {"edge_dim", &n.edge_dim},
                          {"action_dim", &n.action_dim}}) {
    auto v = parse_positive_int(f, path, key);
    if (!v) return v.error();
    *dst = *v;
  }
  return n;
}

Result<std::map<std::string, float>> parse_setting_thresholds(const TensorFile& f,
                                                              const std::string& path) {
  std::map<std::string, float> out;
  const std::string prefix = "threshold.";
  for (const auto& [key, value] : f.metadata) {
    if (key.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const float t = std::strtof(value.c_str(), &end);
    if (key.size() == prefix.size() || value.empty() || *end != '\0' || !std::isfinite(t))
      return Error{path + ": metadata key '" + key + "' is '" + value +
                   "', expected a finite number (a setting's threshold)"};
    out[key.substr(prefix.size())] = t;
  }
  return out;
}

Status parse_threshold_and_env(const TensorFile& f, const std::string& path, float& threshold,
                               std::string& env) {
  auto thr = f.metadata.find("threshold");
  if (thr == f.metadata.end()) {
    return Error{path + ": metadata key 'threshold' is missing (expected a number)"};
  }
  char* end = nullptr;
  threshold = std::strtof(thr->second.c_str(), &end);
  if (thr->second.empty() || *end != '\0' || !std::isfinite(threshold)) {
    return Error{path + ": metadata key 'threshold' is '" + thr->second +
                 "', expected a finite number"};
  }
  auto e = f.metadata.find("env");
  if (e == f.metadata.end() || e->second.empty()) {
    return Error{path + ": metadata key 'env' is missing (expected the environment name)"};
  }
  env = e->second;
  return Ok{};
}

Status check_tensor_set(const TensorFile& f, const std::string& path,
                        const std::vector<TensorSpec>& specs, const std::string& network) {
  for (const auto& s : specs) {
    auto it = f.tensors.find(s.key);
    if (it == f.tensors.end()) {
      return Error{path + ": key '" + s.key + "' is missing (expected F32 " + shape_str(s.shape) +
                   ")"};
    }
    const Tensor& t = it->second;
    if (t.dtype != "F32") {
      return Error{path + ": key '" + s.key + "' has dtype " + t.dtype + ", expected F32"};
    }
    if (t.shape != s.shape) {
      return Error{path + ": key '" + s.key + "' has shape " + shape_str(t.shape) + ", expected " +
                   shape_str(s.shape) + " for the metadata's sizes"};
    }
    for (float v : t.data) {
      if (!std::isfinite(v)) return Error{path + ": key '" + s.key + "' holds NaN or Inf weights"};
    }
  }
  if (f.tensors.size() != specs.size()) {
    for (const auto& [key, t] : f.tensors) {
      bool known = false;
      for (const auto& s : specs) known = known || s.key == key;
      if (!known) return Error{path + ": key '" + key + "' is not part of the " + network};
    }
  }
  return Ok{};
}

int64_t CamModel::parameter_count() const {
  auto lin = [](const Linear& l) { return static_cast<int64_t>(l.w.size() + l.b.size()); };
  auto mlp = [&](const Mlp2& m) { return lin(m.l0) + lin(m.l2); };
  int64_t n = mlp(embed) + mlp(edge_embed) + mlp(field);
  for (int k = 0; k < layers; ++k) n += mlp(fx[k]) + mlp(edge_mlp[k]);
  return n;
}

void CamModel::finalize() {
  const int H = hidden;
  for (Mlp2* m : {&embed, &edge_embed, &field}) {
    transpose_once(m->l0);
    transpose_once(m->l2);
  }
  for (int k = 0; k < layers; ++k) {
    transpose_once(fx[k].l0);
    transpose_once(fx[k].l2);
    transpose_once(edge_mlp[k].l0);
    transpose_once(edge_mlp[k].l2);
  }
  // the agent node input is the one-hot [1, 0, 0]: its embedding is a constant
  VecF z = (embed.l0.w.col(0) + embed.l0.b).cwiseMax(0.0f);
  m0 = embed.l2.w * z + embed.l2.b;
  edge_wn_t.resize(layers);
  edge_wm_t.resize(layers);
  for (int k = 0; k < layers; ++k) {
    edge_wn_t[k] = edge_mlp[k].l0.w.leftCols(H).transpose();
    edge_wm_t[k] = edge_mlp[k].l0.w.rightCols(H).transpose();
  }
  field_wh_t = field.l0.w.leftCols(H).transpose();
  field_wa = field.l0.w.rightCols(action_dim);
  field_w2 = field.l2.w.row(0).transpose();
  field_b2 = field.l2.b[0];
}

Result<CamModel> cam_model_from_tensors(const TensorFile& f, const std::string& path) {
  CamModel m;
  if (auto it = f.metadata.find("method"); it != f.metadata.end() && it->second != "cam")
    return Error{path + ": metadata key 'method' is '" + it->second +
                 "': a learned baseline's model, not a CAM (use --method " + it->second + ")"};
  auto n = parse_net_sizes(f, path);
  if (!n) return n.error();
  m.hidden = n->hidden;
  m.layers = n->layers;
  m.edge_dim = n->edge_dim;
  m.action_dim = n->action_dim;
  if (auto st = parse_threshold_and_env(f, path, m.threshold, m.env); !st) return st.error();
  auto own = parse_setting_thresholds(f, path);
  if (!own) return own.error();
  m.setting_threshold = std::move(*own);
  m.metadata = f.metadata;
  const auto specs = expected_tensors(m.hidden, m.layers, m.edge_dim, m.action_dim);
  if (auto st = check_tensor_set(f, path, specs, "CAM network"); !st) return st.error();
  // one fx network serves both edge types; the file stores it twice and the copies must agree
  for (int k = 0; k < m.layers; ++k) {
    for (const char* suffix : {".0.weight", ".0.bias", ".2.weight", ".2.bias"}) {
      const std::string a = fx_prefix(k, kAgentType) + suffix;
      const std::string o = fx_prefix(k, kObstacleType) + suffix;
      if (f.tensors.at(a).data != f.tensors.at(o).data) {
        return Error{path + ": key '" + o + "' differs from '" + a +
                     "'; the network shares one message network between edge types"};
      }
    }
  }
  fill_mlp(m.embed, f, "embed");
  fill_mlp(m.edge_embed, f, "edge_embed");
  m.fx.resize(m.layers);
  m.edge_mlp.resize(m.layers);
  for (int k = 0; k < m.layers; ++k) {
    fill_mlp(m.fx[k], f, fx_prefix(k, kAgentType));
    fill_mlp(m.edge_mlp[k], f, "edge_mlps." + std::to_string(k));
  }
  fill_mlp(m.field, f, "field");
  m.finalize();
  return m;
}

Result<CamModel> load_cam_model(const std::string& path) {
  auto file = read_safetensors(path);
  if (!file) return file.error();
  return cam_model_from_tensors(*file, path);
}

TensorFile cam_model_to_tensors(const CamModel& m) {
  TensorFile f;
  put_mlp(f, "embed", m.embed);
  put_mlp(f, "edge_embed", m.edge_embed);
  for (int k = 0; k < m.layers; ++k) {
    put_mlp(f, fx_prefix(k, kAgentType), m.fx[k]);
    put_mlp(f, fx_prefix(k, kObstacleType), m.fx[k]);
    put_mlp(f, "edge_mlps." + std::to_string(k), m.edge_mlp[k]);
  }
  put_mlp(f, "field", m.field);
  f.metadata = m.metadata;
  f.metadata["env"] = m.env;
  f.metadata["hidden"] = std::to_string(m.hidden);
  f.metadata["layers"] = std::to_string(m.layers);
  f.metadata["edge_dim"] = std::to_string(m.edge_dim);
  f.metadata["action_dim"] = std::to_string(m.action_dim);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", m.threshold);
  f.metadata["threshold"] = buf;
  return f;
}

CamModel make_random_cam_model(int hidden, int layers, int edge_dim, int action_dim, uint64_t seed,
                               const std::string& env, float threshold) {
  CamModel m;
  m.hidden = hidden;
  m.layers = layers;
  m.edge_dim = edge_dim;
  m.action_dim = action_dim;
  m.threshold = threshold;
  m.env = env;
  Stream rng(seed, 0, 0, 0, StreamPurpose::kTrain);
  init_mlp(m.embed, 3, hidden, hidden, rng);
  init_mlp(m.edge_embed, edge_dim, hidden, hidden, rng);
  m.fx.resize(layers);
  m.edge_mlp.resize(layers);
  for (int k = 0; k < layers; ++k) {
    init_mlp(m.fx[k], hidden, hidden, hidden, rng);
    init_mlp(m.edge_mlp[k], 2 * hidden, hidden, hidden, rng);
  }
  init_mlp(m.field, hidden + action_dim, hidden, 1, rng);
  m.finalize();
  return m;
}

}  // namespace camx
