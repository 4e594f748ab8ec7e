#include "render/trace_file.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/io/input_file.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"

namespace camx::render {

using nlohmann::json;

std::string trace_json(const TraceInfo& info, const EpisodeTrace& t) {
  const int N = t.n_agents, S = t.state_dim, P = t.pos_dim;
  json obstacles = json::array(), goals = json::array(), states = json::array(),
       danger = json::array(), at_goal = json::array();
  const int rows = t.n_obstacles > 0 ? static_cast<int>(t.obstacle.size()) / t.n_obstacles : 0;
  for (int o = 0; o < t.n_obstacles; ++o) {
    json q = json::array();
    for (int d = 0; d < rows; ++d)
      q.push_back(t.obstacle[static_cast<size_t>(d) * t.n_obstacles + o]);
    obstacles.push_back(q);
  }
  for (int i = 0; i < N; ++i) {
    json g = json::array();
    for (int d = 0; d < P; ++d) g.push_back(t.goal[static_cast<size_t>(d) * N + i]);
    goals.push_back(g);
  }
  for (int k = 0; k < t.states(); ++k) {
    json frame = json::array(), dk = json::array(), gk = json::array();
    const float* x = t.state.data() + static_cast<size_t>(k) * S * N;
    for (int i = 0; i < N; ++i) {
      json a = json::array();
      for (int v = 0; v < S; ++v) a.push_back(x[static_cast<size_t>(v) * N + i]);
      frame.push_back(a);
      dk.push_back(t.danger[static_cast<size_t>(k) * N + i]);
      gk.push_back(t.at_goal[static_cast<size_t>(k) * N + i]);
    }
    states.push_back(frame);
    danger.push_back(dk);
    at_goal.push_back(gk);
  }
  json j = {{"format", "camx-trace-1"},
            {"env", info.env},
            {"setting", info.setting},
            {"point", info.point},
            {"method", info.method},
            {"model", info.model},
            {"case", info.case_index},
            {"case_seed", info.case_seed},
            {"agents", N},
            {"map_size", t.map_size},
            {"state_dim", S},
            {"pos_dim", P},
            {"safety_rate", info.metrics.safety_rate},
            {"reward", info.metrics.reward},
            {"success_rate", info.metrics.success_rate},
            {"obstacles", obstacles},
            {"goals", goals},
            {"states", states},
            {"danger", danger},
            {"at_goal", at_goal},
            {"chase", t.chase}};
  if (!t.slot.empty()) j["slot"] = t.slot;
  return j.dump() + "\n";
}

namespace {

struct Reader {
  const json& j;
  std::string bad;  // the first problem

  bool fail(const std::string& m) {
    if (bad.empty()) bad = m;
    return false;
  }
  static bool has_type(const json& v, json::value_t type) {
    switch (type) {
      case json::value_t::number_float:
        return v.is_number() && std::isfinite(v.get<double>());
      case json::value_t::number_unsigned:
        return v.is_number_integer() && v >= 0;
      case json::value_t::number_integer:
        return v.is_number_integer();
      default:
        return v.type() == type;
    }
  }
  static const char* type_name(json::value_t type) {
    switch (type) {
      case json::value_t::number_float:
        return "a finite number";
      case json::value_t::number_unsigned:
        return "a non-negative integer";
      case json::value_t::number_integer:
        return "an integer";
      case json::value_t::string:
        return "a string";
      case json::value_t::boolean:
        return "true or false";
      case json::value_t::array:
        return "an array";
      default:
        return "a value of another type";
    }
  }
  const json* need(const char* key, json::value_t type) {
    auto it = j.find(key);
    if (it == j.end()) return fail(std::string("key '") + key + "' is missing"), nullptr;
    if (!has_type(*it, type))
      return fail(std::string("key '") + key + "' must be " + type_name(type)), nullptr;
    return &*it;
  }
  // an optional key: its value, or `fallback` when absent; a present key of the wrong type fails
  template <typename T>
  T opt(const char* key, json::value_t type, T fallback) {
    auto it = j.find(key);
    if (it == j.end() || it->is_null()) return fallback;
    if (!has_type(*it, type))
      return fail(std::string("key '") + key + "' must be " + type_name(type)), fallback;
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (*it > std::numeric_limits<T>::max() || *it < std::numeric_limits<T>::min())
        return fail(std::string("key '") + key + "' is out of range"), fallback;
    }
    return it->get<T>();
  }
  // checks that `a` is a (count x dim) array of finite numbers
  bool shape(const json& a, const std::string& key, int count, int dim) {
    if (!a.is_array() || static_cast<int64_t>(a.size()) != count)
      return fail("key '" + key + "' must have " + std::to_string(count) + " entries");
    for (int i = 0; i < count; ++i) {
      const json& r = a[static_cast<size_t>(i)];
      if (!r.is_array() || static_cast<int64_t>(r.size()) != dim)
        return fail("key '" + key + "' entry " + std::to_string(i) + " must hold " +
                    std::to_string(dim) + " numbers");
      for (int d = 0; d < dim; ++d)
        if (!has_type(r[static_cast<size_t>(d)], json::value_t::number_float))
          return fail("key '" + key + "' entry " + std::to_string(i) +
                      " holds a non-number or a non-finite number");
    }
    return true;
  }
  // a checked (count x dim) array into SoA rows (dim x count) at out[base + d * stride + i]
  bool matrix(const json& a, const std::string& key, int count, int dim, std::vector<float>& out,
              size_t base, size_t stride) {
    if (!shape(a, key, count, dim)) return false;
    for (int i = 0; i < count; ++i)
      for (int d = 0; d < dim; ++d) {
        const double v = a[static_cast<size_t>(i)][static_cast<size_t>(d)].get<double>();
        if (std::abs(v) > std::numeric_limits<float>::max())
          return fail("key '" + key + "' entry " + std::to_string(i) + " is out of range");
        out[base + static_cast<size_t>(d) * stride + i] = static_cast<float>(v);
      }
    return true;
  }
  // one state's flags (N of them) into out[base + i]
  bool flags(const json& row, const char* key, int k, int N, std::vector<uint8_t>& out,
             size_t base) {
    if (!row.is_array() || static_cast<int64_t>(row.size()) != N)
      return fail(std::string("key '") + key + "' state " + std::to_string(k) + " must hold " +
                  std::to_string(N) + " flags");
    for (int i = 0; i < N; ++i) {
      const json& v = row[static_cast<size_t>(i)];
      if (!v.is_boolean() && !v.is_number())
        return fail(std::string("key '") + key + "' state " + std::to_string(k) +
                    " holds a flag that is not a number or true/false");
      out[base + i] = v.is_boolean() ? v.get<bool>() : v.get<double>() != 0;
    }
    return true;
  }
};

}  // namespace

namespace {

// the trace's env, sizes and map against what camx knows of its env => f
Status read_dims(const std::string& path, const json& env, const json& n, const json& sd,
                 const json& pd, const json& size, TraceFile& f) {
  EpisodeTrace& t = f.trace;
  f.info.env = env.get<std::string>();
  if (n < 1 || n > kMaxAgents || sd < 2 || sd > 64 || pd < 2 || pd > sd)
    return Error{"trace " + path + ": keys 'agents', 'state_dim', 'pos_dim' must be in [1, " +
                 std::to_string(kMaxAgents) + "], [2, 64] and [2, state_dim]"};
  t.n_agents = n.get<int>();
  t.state_dim = sd.get<int>();
  t.pos_dim = pd.get<int>();
  const Env* e = find_env(f.info.env);
  if (e && (e->spec().state_dim != t.state_dim || e->spec().pos_dim != t.pos_dim))
    return Error{"trace " + path + ": env '" + f.info.env + "' has state_dim " +
                 std::to_string(e->spec().state_dim) + " and pos_dim " +
                 std::to_string(e->spec().pos_dim) + ", the trace says " +
                 std::to_string(t.state_dim) + " and " + std::to_string(t.pos_dim)};
  // an env's own dims may be any (the arms' goal is a joint configuration); another env's
  // trace is drawn as positions on a map
  if (!e && t.pos_dim > 3)
    return Error{"trace " + path + ": key 'pos_dim' must be 2 or 3 for env '" + f.info.env +
                 "' (not one of camx's), got " + std::to_string(t.pos_dim)};
  const double side = size.get<double>();
  if (!(side > 0) || side > kMaxMapSide)
    return Error{"trace " + path + ": key 'map_size' must be in (0, " +
                 std::to_string(kMaxMapSide) + "]"};
  t.map_size = static_cast<float>(side);
  return Ok{};
}

// key 'slot' (each agent's fixed place: the arms' bases), for envs that have places
Status read_slots(const json& j, const std::string& path, TraceFile& f) {
  const int N = f.trace.n_agents;
  const Env* e = find_env(f.info.env);
  const int places = e ? e->spec().slots : 0;
  if (places == 0)
    return Error{"trace " + path + ": key 'slot': env '" + f.info.env +
                 "' has no fixed places for its agents"};
  const json& sl = j["slot"];
  bool ok = sl.is_array() && static_cast<int64_t>(sl.size()) == N;
  for (size_t i = 0; ok && i < sl.size(); ++i)
    ok = sl[i].is_number_integer() && sl[i] >= 0 && sl[i] < places;
  if (!ok)
    return Error{"trace " + path + ": key 'slot' must hold " + std::to_string(N) +
                 " integers in [0, " + std::to_string(places - 1) + "] (each agent's place)"};
  f.trace.slot = sl.get<std::vector<int>>();
  return Ok{};
}

}  // namespace

Result<TraceFile> read_trace(const std::string& path) {
  if (auto st = check_input_file(path, "trace", kMaxTraceBytes); !st) return st.error();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{"cannot read trace " + path};
  std::stringstream ss;
  ss << in.rdbuf();
  json j = json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return Error{
        "trace " + path +
        " is not JSON (a camx-trace-1 file of `camx sweep` or `camx eval --video` was expected)"};
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || *format != "camx-trace-1")
    return Error{"trace " + path + ": key 'format' must be \"camx-trace-1\""};
  Reader r{j, {}};
  TraceFile f;
  const json* env = r.need("env", json::value_t::string);
  const json* n = r.need("agents", json::value_t::number_unsigned);
  const json* size = r.need("map_size", json::value_t::number_float);
  const json* sd = r.need("state_dim", json::value_t::number_unsigned);
  const json* pd = r.need("pos_dim", json::value_t::number_unsigned);
  const json* obs = r.need("obstacles", json::value_t::array);
  const json* goals = r.need("goals", json::value_t::array);
  const json* states = r.need("states", json::value_t::array);
  const json* danger = r.need("danger", json::value_t::array);
  const json* at_goal = r.need("at_goal", json::value_t::array);
  using V = json::value_t;
  f.info.setting = r.opt<std::string>("setting", V::string, "");
  f.info.method = r.opt<std::string>("method", V::string, "");
  f.info.model = r.opt<std::string>("model", V::string, "");
  f.info.point = r.opt<int>("point", V::number_integer, -1);
  f.info.case_index = r.opt<int>("case", V::number_unsigned, 0);
  f.info.case_seed = r.opt<uint64_t>("case_seed", V::number_unsigned, 0);
  f.info.metrics.safety_rate = r.opt<double>("safety_rate", V::number_float, 0.0);
  f.info.metrics.reward = r.opt<double>("reward", V::number_float, 0.0);
  f.info.metrics.success_rate = r.opt<double>("success_rate", V::number_float, 0.0);
  EpisodeTrace& t = f.trace;
  t.chase = r.opt<bool>("chase", V::boolean, false);
  if (!r.bad.empty()) return Error{"trace " + path + ": " + r.bad};
  if (Status st = read_dims(path, *env, *n, *sd, *pd, *size, f); !st) return st.error();
  const int N = t.n_agents, S = t.state_dim;
  const int K = static_cast<int>(std::min<size_t>(states->size(), 1u << 30));
  if (K < 1) return Error{"trace " + path + ": key 'states' is empty"};
  if (static_cast<int>(danger->size()) != K || static_cast<int>(at_goal->size()) != K)
    return Error{"trace " + path + ": keys 'danger' and 'at_goal' must have one entry per state (" +
                 std::to_string(K) + ")"};
  // every shape is checked against what the file holds before anything is allocated for it
  t.n_obstacles = static_cast<int>(std::min<size_t>(obs->size(), 1u << 30));
  t.obstacle.assign(static_cast<size_t>(2) * t.n_obstacles, 0);
  t.goal.assign(static_cast<size_t>(t.pos_dim) * N, 0);
  if (r.matrix(*obs, "obstacles", t.n_obstacles, 2, t.obstacle, 0,
               static_cast<size_t>(t.n_obstacles)) &&
      r.shape((*states)[0], "states[0]", N, S) && r.shape(*goals, "goals", N, t.pos_dim))
    r.matrix(*goals, "goals", N, t.pos_dim, t.goal, 0, static_cast<size_t>(N));
  for (int k = 0; k < K && r.bad.empty(); ++k) {
    // states 0..k-1 held S x N numbers each, so growing by one more is bounded by the file
    t.state.resize(static_cast<size_t>(k + 1) * S * N);
    t.danger.resize(static_cast<size_t>(k + 1) * N);
    t.at_goal.resize(static_cast<size_t>(k + 1) * N);
    r.matrix((*states)[static_cast<size_t>(k)], "states[" + std::to_string(k) + "]", N, S, t.state,
             static_cast<size_t>(k) * S * N, static_cast<size_t>(N)) &&
        r.flags((*danger)[static_cast<size_t>(k)], "danger", k, N, t.danger,
                static_cast<size_t>(k) * N) &&
        r.flags((*at_goal)[static_cast<size_t>(k)], "at_goal", k, N, t.at_goal,
                static_cast<size_t>(k) * N);
  }
  if (!r.bad.empty()) return Error{"trace " + path + ": " + r.bad};
  if (j.contains("slot"))
    if (Status st = read_slots(j, path, f); !st) return st.error();
  return f;
}

}  // namespace camx::render
