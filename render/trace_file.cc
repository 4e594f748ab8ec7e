#include "render/trace_file.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/input_file.h"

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
  const std::string& path;
  const json& j;
  std::string bad;  // the first problem

  const json* need(const char* key, json::value_t type) {
    auto it = j.find(key);
    if (it == j.end()) return fail(std::string("key '") + key + "' is missing");
    const bool number = type == json::value_t::number_float;
    const bool ok = number ? it->is_number()
                           : it->type() == type || (type == json::value_t::number_unsigned &&
                                                    it->is_number_integer() && *it >= 0);
    if (!ok) return fail(std::string("key '") + key + "' has the wrong type");
    return &*it;
  }
  const json* fail(const std::string& m) {
    if (bad.empty()) bad = m;
    return nullptr;
  }
  // a (count x dim) array of numbers into SoA rows (dim x count)
  bool matrix(const json& a, const char* key, int count, int dim, std::vector<float>& out,
              size_t base, size_t stride) {
    if (!a.is_array() || static_cast<int>(a.size()) != count)
      return fail(std::string("key '") + key + "' must have " + std::to_string(count) + " entries"),
             false;
    for (int i = 0; i < count; ++i) {
      const json& r = a[static_cast<size_t>(i)];
      if (!r.is_array() || static_cast<int>(r.size()) != dim)
        return fail(std::string("key '") + key + "' entry " + std::to_string(i) + " must hold " +
                    std::to_string(dim) + " numbers"),
               false;
      for (int d = 0; d < dim; ++d) {
        if (!r[static_cast<size_t>(d)].is_number())
          return fail(std::string("key '") + key + "' entry " + std::to_string(i) +
                      " holds a non-number"),
                 false;
        out[base + static_cast<size_t>(d) * stride + i] = r[static_cast<size_t>(d)].get<float>();
      }
    }
    return true;
  }
};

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
  if (j.value("format", "") != "camx-trace-1")
    return Error{"trace " + path + ": key 'format' must be \"camx-trace-1\""};
  Reader r{path, j, {}};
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
  if (!r.bad.empty()) return Error{"trace " + path + ": " + r.bad};
  f.info.env = env->get<std::string>();
  f.info.setting = j.value("setting", "");
  f.info.method = j.value("method", "");
  f.info.model = j.value("model", "");
  f.info.point = j.value("point", -1);
  f.info.case_index = j.value("case", 0);
  f.info.case_seed = j.value("case_seed", uint64_t{0});
  f.info.metrics.safety_rate = j.value("safety_rate", 0.0);
  f.info.metrics.reward = j.value("reward", 0.0);
  f.info.metrics.success_rate = j.value("success_rate", 0.0);
  EpisodeTrace& t = f.trace;
  t.n_agents = n->get<int>();
  t.state_dim = sd->get<int>();
  t.pos_dim = pd->get<int>();
  t.map_size = size->get<float>();
  t.chase = j.value("chase", false);
  if (t.n_agents < 1 || t.state_dim < 2 || t.pos_dim < 2 || t.pos_dim > t.state_dim)
    return Error{
        "trace " + path +
        ": keys 'agents', 'state_dim', 'pos_dim' must be >= 1, >= 2 and in [2, state_dim]"};
  if (!(t.map_size > 0)) return Error{"trace " + path + ": key 'map_size' must be positive"};
  const int N = t.n_agents, S = t.state_dim;
  t.n_obstacles = static_cast<int>(obs->size());
  const int odim =
      t.n_obstacles > 0 && (*obs)[0].is_array() ? static_cast<int>((*obs)[0].size()) : 2;
  t.obstacle.assign(static_cast<size_t>(odim) * t.n_obstacles, 0);
  t.goal.assign(static_cast<size_t>(t.pos_dim) * N, 0);
  const int K = static_cast<int>(states->size());
  if (K < 1) return Error{"trace " + path + ": key 'states' is empty"};
  if (static_cast<int>(danger->size()) != K || static_cast<int>(at_goal->size()) != K)
    return Error{"trace " + path + ": keys 'danger' and 'at_goal' must have one entry per state (" +
                 std::to_string(K) + ")"};
  t.state.assign(static_cast<size_t>(K) * S * N, 0);
  t.danger.assign(static_cast<size_t>(K) * N, 0);
  t.at_goal.assign(static_cast<size_t>(K) * N, 0);
  r.matrix(*obs, "obstacles", t.n_obstacles, odim, t.obstacle, 0,
           static_cast<size_t>(t.n_obstacles));
  r.matrix(*goals, "goals", N, t.pos_dim, t.goal, 0, static_cast<size_t>(N));
  for (int k = 0; k < K && r.bad.empty(); ++k) {
    r.matrix((*states)[static_cast<size_t>(k)], "states", N, S, t.state,
             static_cast<size_t>(k) * S * N, static_cast<size_t>(N));
    for (const auto& [key, src, dst] :
         {std::tuple{"danger", danger, &t.danger}, std::tuple{"at_goal", at_goal, &t.at_goal}}) {
      const json& row = (*src)[static_cast<size_t>(k)];
      if (!row.is_array() || static_cast<int>(row.size()) != N) {
        r.fail(std::string("key '") + key + "' state " + std::to_string(k) + " must hold " +
               std::to_string(N) + " flags");
        break;
      }
      for (int i = 0; i < N; ++i)
        (*dst)[static_cast<size_t>(k) * N + i] = row[static_cast<size_t>(i)].is_number() &&
                                                 row[static_cast<size_t>(i)].get<double>() != 0;
    }
  }
  if (!r.bad.empty()) return Error{"trace " + path + ": " + r.bad};
  if (j.contains("slot")) {
    const json& sl = j["slot"];
    bool ok = sl.is_array() && static_cast<int>(sl.size()) == N;
    for (size_t i = 0; ok && i < sl.size(); ++i) ok = sl[i].is_number_integer() && sl[i].get<int>() >= 0;
    if (!ok)
      return Error{"trace " + path + ": key 'slot' must hold " + std::to_string(N) +
                   " non-negative integers (each agent's place)"};
    t.slot = sl.get<std::vector<int>>();
  }
  return f;
}

}  // namespace camx::render
