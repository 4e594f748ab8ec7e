#include "cli/run/sweep_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/run/output.h"
#include "core/io/input_file.h"
#include "core/io/scenario.h"
#include "core/io/yaml_keys.h"
#include "core/nn/cam_model.h"
#include "core/policy/cam.h"
#include "core/policy/learned.h"
#include "envs/registry.h"
#include "envs/swarm_scene.h"

namespace camx::run {

const std::vector<SweepKey>& sweep_keys() {
  static const std::vector<SweepKey> keys = {
      {"env", "a string", "the world (camx eval --help lists them; default car)"},
      {"setting", "a string",
       "the scene distribution (default: the env's, mixed; ur5: ur5); camx eval --help lists "
       "each env's"},
      {"methods", "a list of strings",
       "the methods run at every grid point (default [cam]); the CAM methods run once per model, "
       "the learned baselines (ddpg, macbf, gcbfplus) with the model of their name, the others once"},
      {"model", "a string", "the one CAM model file (relative to the sweep file)"},
      {"models", "a mapping",
       "name: file, or name: {path, threshold}, of several models (CAMs under any name, a "
       "learned baseline's under the name of its method)"},
      {"models.NAME.path", "a string", "the entry's model file (relative to the sweep file)"},
      {"models.NAME.threshold", "a number", "the entry's admissibility threshold (CAMs only)"},
      {"grid", "a mapping", "the axes of the grid, whose product is the sweep's points"},
      {"grid.agents", "a list of integers", "agent counts (outermost axis)"},
      {"grid.obstacles", "a list of integers", "obstacle counts (static setting)"},
      {"grid.size", "a list of integers", "map sides"},
      {"grid.density", "a list of numbers", "obstacle densities (candidates per unit area)"},
      {"cases", "an integer", "episodes per point and method; case k runs case seed seed + k"},
      {"seed", "a non-negative integer", "the base case seed (default 0)"},
      {"max_steps", "an integer", "step limit per episode (default: the setting's)"},
      {"candidates", "an integer", "candidate actions per agent and step (default: the env's)"},
      {"threads", "an integer", "worker threads (0: all cores; results do not depend on it)"},
      {"out", "a string", "the output directory (relative to the working directory)"},
      {"traces", "a mapping", "the episodes whose every state is written for rendering"},
      {"traces.cases", "a list of integers", "the traced cases"},
      {"traces.agents", "a list of integers", "at these agent counts (default: every point)"},
      {"traces.video", "true or false", "also draw each traced episode as an MP4"},
      {"threshold", "a number", "admissible: phi > threshold, for every CAM model (default: each "
                                "model's own)"},
      {"preferred_candidate", "true or false",
       "the last candidate is the env's preferred action, where it has one (default: the env's)"},
  };
  return keys;
}

namespace {

namespace fs = std::filesystem;

// the names of the table's keys under a prefix ("" the top level, "grid.", "traces.", "models.*.")
std::vector<std::string> keys_under(const std::string& prefix) {
  std::vector<std::string> k;
  for (const SweepKey& key : sweep_keys()) {
    const std::string name = key.name;
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    if (rest.find('.') == std::string::npos) k.push_back(rest);
  }
  return k;
}

const std::vector<std::string> kTopKeys = keys_under("");
const std::vector<std::string> kTraceKeys = keys_under("traces.");
const std::vector<std::string> kGridKeys = keys_under("grid.");
const std::vector<std::string> kModelKeys = keys_under("models.NAME.");

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  Error at(const YAML::Node& node, const std::string& what) const {
    // a key the file does not have is no place in it: the message names the file
    if (!node.IsDefined() || node.Mark().is_null()) return Error{path_ + ": " + what};
    return Error{file_position(path_, node.Mark().line, node.Mark().column) + ": " + what};
  }

  template <class T>
  Result<T> scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) return at(node, "key '" + key + "': expected " + expected_kind<T>());
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      return at(node, "key '" + key + "': expected " + expected_kind<T>() + ", got '" +
                          node.Scalar() + "'");
    }
  }

  // a scalar or a list of scalars => a list
  template <class T>
  Result<std::vector<T>> list(const YAML::Node& node, const std::string& key) const {
    std::vector<T> out;
    if (node.IsScalar()) {
      auto v = scalar<T>(node, key);
      if (!v) return v.error();
      out.push_back(*v);
      return out;
    }
    if (!node.IsSequence() || node.size() == 0) {
      return at(node, "key '" + key + "': expected " + expected_kind<T>() +
                          " or a non-empty list of them");
    }
    for (const auto& item : node) {
      auto v = scalar<T>(item, key);
      if (!v) return v.error();
      out.push_back(*v);
    }
    return out;
  }

  Status unknown(const YAML::Node& key_node, const std::vector<std::string>& valid) const {
    if (!key_node.IsScalar())
      return at(key_node, "a key must be a plain name, not a list or a mapping");
    const std::string key = key_node.Scalar();
    for (const auto& v : valid) {
      if (v == key) return Ok{};
    }
    const std::string near = nearest_key(key, valid);
    return at(key_node, "unknown key '" + key + "'" +
                            (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// a density as it is printed in rows (shortest form that reads back the same)
std::string fmt_g(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  f.push_back(cur);
  return f;
}

constexpr int kRowFields = 17;

// the scalar keys, the env's defaults under them
Status read_scalars(const Reader& r, YAML::Node root, SweepSpec& s) {
  auto get = [&](const char* key, auto& dst) -> Status {
    using T = std::decay_t<decltype(dst)>;
    if (!root[key]) return Ok{};
    auto v = r.scalar<T>(root[key], key);
    if (!v) return v.error();
    dst = *v;
    return Ok{};
  };
  s.env = kDefaultWorld;
  if (Status st = get("env", s.env); !st) return st.error();
  const Env* env = find_env(s.env);
  if (!env)
    return r.at(root["env"], "key 'env': unknown env '" + s.env + "' (available: " +
                                 world_names_text() + "; sweeps run the swarm envs)");
  // the env's defaults for what the file does not say
  s.setting = env->spec().default_setting;
  if (Status st = get("setting", s.setting); !st) return st.error();
  const RunDefaults defaults = env->defaults(s.setting);
  EvalConfig& b = s.base;
  b.max_steps = defaults.max_steps;
  b.policy.candidates = defaults.candidates;
  b.policy.preferred_candidate = defaults.preferred_candidate;
  for (Status st : {get("cases", b.cases), get("seed", b.seed), get("max_steps", b.max_steps),
                    get("candidates", b.policy.candidates),
                    get("preferred_candidate", b.policy.preferred_candidate),
                    get("threads", b.threads), get("out", s.out)}) {
    if (!st) return st.error();
  }
  if (b.policy.preferred_candidate)
    if (auto st = preferred_action_applies(env->spec()); !st)
      return r.at(root["preferred_candidate"], "key 'preferred_candidate': " + st.error().message);
  b.task = &task_of_setting(s.setting);
  if (root["threshold"]) {
    auto v = r.scalar<double>(root["threshold"], "threshold");
    if (!v) return v.error();
    if (!std::isfinite(*v))
      return r.at(root["threshold"], "key 'threshold': expected a finite number");
    s.threshold = *v;
  }
  auto range = [&](const char* key, long long v, long long lo, long long hi) -> Status {
    if (v >= lo && v <= hi) return Ok{};
    return r.at(root[key], std::string("key '") + key + "': expected an integer in [" +
                               std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                               std::to_string(v));
  };
  for (Status st :
       {range("cases", b.cases, 1, 1000000), range("max_steps", b.max_steps, 1, 1000000),
        range("candidates", b.policy.candidates, 1, 1000000),
        range("threads", b.threads, 0, 4096)}) {
    if (!st) return st.error();
  }
  if (!s.out.empty() && fs::path(s.out).is_relative())
    s.out = fs::path(s.out).lexically_normal().string();

  return Ok{};
}

// `model: PATH` (named after the file) or `models: {name: PATH, ...}`; where each was given
Status read_models(const Reader& r, YAML::Node root, SweepSpec& s,
                   std::vector<YAML::Node>& model_nodes) {
  const fs::path base = fs::path(r.path()).parent_path();
  auto resolve = [&](const std::string& p) {
    return fs::path(p).is_relative() ? (base / p).lexically_normal().string() : p;
  };
  if (root["model"] && root["models"])
    return r.at(root["models"], "give either 'model' or 'models', not both");
  if (root["model"]) {
    auto p = r.scalar<std::string>(root["model"], "model");
    if (!p) return p.error();
    s.models.push_back(
        {fs::path(*p).stem().string(), resolve(*p), std::nullopt, nullptr, nullptr, {}});
    model_nodes.push_back(root["model"]);
  } else if (root["models"]) {
    if (!root["models"].IsMap() || root["models"].size() == 0) {
      return r.at(root["models"], "key 'models': expected a mapping of names to model files");
    }
    for (const auto& kv : root["models"]) {
      auto name = r.scalar<std::string>(kv.first, "models");
      if (!name) return name.error();
      const std::string key = "models." + *name;
      if (name->empty() || name->find_first_of(",\"\n") != std::string::npos) {
        return r.at(kv.first,
                    "key 'models': a model name must be non-empty without commas or quotes");
      }
      // `name: PATH`, or `name: {path: PATH, threshold: T}`
      std::optional<double> threshold;
      if (kv.second.IsMap()) {
        if (auto st = check_unique_keys(r.path(), kv.second); !st) return st.error();
        for (const auto& entry : kv.second)
          if (Status st = r.unknown(entry.first, kModelKeys); !st) return st.error();
        if (!kv.second["path"])
          return r.at(kv.second, "key '" + key +
                                     "': expected a model file, or a mapping with "
                                     "'path' (and 'threshold')");
        if (const YAML::Node t = kv.second["threshold"]) {
          auto v = r.scalar<double>(t, key + ".threshold");
          if (!v) return v.error();
          if (!std::isfinite(*v))
            return r.at(t, "key '" + key + ".threshold': expected a finite number");
          if (find_learned_method(*name))
            return r.at(t, "key '" + key + ".threshold': applies to CAM models; " + *name +
                               " is a learned baseline");
          threshold = *v;
        }
      }
      // (a YAML::Node assigned to refers on to its node: one initialised once)
      const YAML::Node path_node = kv.second.IsMap() ? kv.second["path"] : kv.second;
      auto p = r.scalar<std::string>(path_node, kv.second.IsMap() ? key + ".path" : key);
      if (!p) return p.error();
      s.models.push_back({*name, resolve(*p), threshold, nullptr, nullptr, {}});
      model_nodes.push_back(path_node);
    }
  }
  return Ok{};
}

// the methods, each once per model when it scores with one
Status read_methods(const Reader& r, YAML::Node root, const Env& env, SweepSpec& s) {
  // methods
  std::vector<std::string> methods = {"cam"};
  if (root["methods"]) {
    auto m = r.list<std::string>(root["methods"], "methods");
    if (!m) return m.error();
    methods = *m;
  }
  for (size_t i = 0; i < methods.size(); ++i) {
    auto m = find_method(methods[i]);
    const YAML::Node where =
        root["methods"] && root["methods"].IsSequence() ? root["methods"][i] : root["methods"];
    if (!m) return r.at(where, "key 'methods': " + m.error().message);
    if (auto st = method_applies(**m, env.spec()); !st)
      return r.at(where, "key 'methods': " + st.error().message);
    for (const SweepRun& run : s.runs) {
      if (run.method == *m)
        return r.at(where, "key 'methods': '" + methods[i] + "' is listed twice");
    }
    const bool learned = (*m)->uses_model();
    const size_t before = s.runs.size();
    for (const SweepModel& model : s.models)
      if (learned && model.serves(**m)) s.runs.push_back({*m, model.name});
    if (!learned) s.runs.push_back({*m, ""});
    if (s.runs.size() == before)
      return r.at(where, "key 'methods': method '" + methods[i] + "' needs a model: add " +
                             ((*m)->learned() ? "'" + methods[i] + ": PATH' under 'models:'"
                                              : std::string("'model: PATH' or 'models:'")));
  }
  const bool cams = std::any_of(s.models.begin(), s.models.end(),
                                [](const SweepModel& m) { return m.serves(cam_method()); });
  if (s.threshold && !cams)
    return r.at(root["threshold"],
                "key 'threshold': applies to the CAM methods; the sweep has no model");
  return Ok{};
}

// every model file loaded and matched to the env
Status load_models(const Reader& r, const std::vector<YAML::Node>& model_nodes, const Env& env,
                   SweepSpec& s) {
  for (size_t i = 0; i < s.models.size(); ++i) {
    if (const LearnedMethod* kind = find_learned_method(s.models[i].name)) {
      auto b = load_baseline_model(s.models[i].path);
      if (!b) return r.at(model_nodes[i], "model '" + s.models[i].name + "': " + b.error().message);
      if (auto st = baseline_fits(*b, *kind, env.spec()); !st)
        return r.at(model_nodes[i], "model '" + s.models[i].name + "' (" + s.models[i].path + ") " +
                                        st.error().message);
      s.models[i].baseline = std::make_shared<const BaselineModel>(std::move(*b));
      continue;
    }
    auto m = load_cam_model(s.models[i].path);
    if (!m) return r.at(model_nodes[i], "model '" + s.models[i].name + "': " + m.error().message);
    if (auto st = model_fits_env(*m, env.spec()); !st)
      return r.at(model_nodes[i], "model '" + s.models[i].name + "' (" + s.models[i].path + ") " +
                                      st.error().message);
    if (const auto t = s.models[i].threshold ? s.models[i].threshold : s.threshold) {
      m->threshold = static_cast<float>(*t);
    } else {
      m->threshold = m->threshold_in(s.setting);
      s.models[i].threshold_source = m->threshold_source(s.setting);
    }
    s.models[i].model = std::make_shared<const CamModel>(std::move(*m));
  }
  return Ok{};
}

// the traced episodes (key 'traces': cases, agents of the grid, whether to draw videos)
Status read_traces(const Reader& r, YAML::Node root, const std::vector<int>& agents, SweepSpec& s) {
  if (const YAML::Node traces = root["traces"]) {
    if (!traces.IsMap() || !traces["cases"]) {
      return r.at(
          traces,
          "key 'traces': expected a mapping with 'cases' (and optionally 'agents', 'video')");
    }
    for (const auto& kv : traces) {
      if (auto st = r.unknown(kv.first, kTraceKeys); !st) return st.error();
    }
    auto tc = r.list<int>(traces["cases"], "traces.cases");
    if (!tc) return tc.error();
    for (int k : *tc) {
      if (k < 0 || k >= s.base.cases) {
        return r.at(traces["cases"],
                    "key 'traces.cases': case " + std::to_string(k) + " is not in [0, cases)");
      }
    }
    s.trace_cases = *tc;
    if (traces["agents"]) {
      auto ta = r.list<int>(traces["agents"], "traces.agents");
      if (!ta) return ta.error();
      for (int n : *ta) {
        if (std::find(agents.begin(), agents.end(), n) == agents.end()) {
          return r.at(traces["agents"], "key 'traces.agents': " + std::to_string(n) +
                                            " is not an agent count of the grid");
        }
      }
      s.trace_agents = *ta;
    }
    if (traces["video"]) {
      auto v = r.scalar<bool>(traces["video"], "traces.video");
      if (!v) return v.error();
      s.trace_video = *v;
    }
  }
  return Ok{};
}

// the grid's points (the product of its axes, agents outermost) and the traced episodes
Status read_grid(const Reader& r, YAML::Node root, const Env& env, SweepSpec& s) {
  const RunDefaults defaults = env.defaults(s.setting);
  // the grid: the product of its axes, agents outermost
  std::vector<int> agents = {defaults.agents}, obstacles = {-1}, sizes = {0};
  std::vector<double> densities = {-1.0};
  const YAML::Node grid = root["grid"];
  if (grid) {
    if (!grid.IsMap())
      return r.at(grid,
                  "key 'grid': expected a mapping of axes (agents, obstacles, size, density)");
    for (const auto& kv : grid) {
      if (auto st = r.unknown(kv.first, kGridKeys); !st) return st.error();
    }
    auto axis = [&](const char* key, auto& dst, double lo, double hi) -> Status {
      using T = typename std::decay_t<decltype(dst)>::value_type;
      if (!grid[key]) return Ok{};
      auto v = r.list<T>(grid[key], std::string("grid.") + key);
      if (!v) return v.error();
      for (size_t i = 0; i < v->size(); ++i) {
        const double x = static_cast<double>((*v)[i]);
        if (!(x >= lo && x <= hi)) {
          const YAML::Node n = grid[key].IsSequence() ? grid[key][i] : grid[key];
          return r.at(n, std::string("key 'grid.") + key + "': expected values in [" + fmt_g(lo) +
                             ", " + fmt_g(hi) + "], got " + fmt_g(x));
        }
      }
      dst = *v;
      return Ok{};
    };
    for (Status st : {axis("agents", agents, 1, 1 << 20), axis("obstacles", obstacles, 0, 1 << 20),
                      axis("size", sizes, 1, 1 << 16), axis("density", densities, 0, 1e4)}) {
      if (!st) return st.error();
    }
    if (grid["obstacles"] && !defaults.obstacle_count) {
      return r.at(grid["obstacles"], "key 'grid.obstacles': applies to the static setting only");
    }
  }
  if (Status st = read_traces(r, root, agents, s); !st) return st;
  for (int n : agents) {
    for (int d : obstacles) {
      for (int size : sizes) {
        for (double density : densities) {
          auto p = env.setting_params(s.setting, n, d);
          if (!p) return r.at(root["setting"] ? root["setting"] : root, p.error().message);
          if (size > 0) p->size = size;
          if (density >= 0) {  // a grid density is the density of every scene
            p->density = density;
            p->random_density = false;
          }
          if (auto st = validate_scene_params(*p); !st) {
            return r.at(grid ? grid : root, "grid point (agents " + std::to_string(n) +
                                                ", obstacles " + std::to_string(d) + ", size " +
                                                std::to_string(p->size) + ", density " +
                                                fmt_g(p->density) + "): " + st.error().message);
          }
          SweepPoint pt;
          pt.agents = p->agents;
          pt.obstacles = d;
          pt.size = p->size;
          pt.density = p->density;
          pt.scene = *p;
          s.points.push_back(pt);
        }
      }
    }
  }
  return Ok{};
}

}  // namespace


Result<SweepSpec> read_sweep(const std::string& path, bool check_models) {
  if (auto st = check_input_file(path, "sweep file", kMaxConfigBytes); !st) return st.error();
  if (!std::ifstream(path)) return Error{path + ": cannot open sweep file"};
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    return Error{file_position(path, e.mark.line, e.mark.column) + ": YAML syntax error: " + e.msg};
  } catch (const YAML::Exception& e) {
    return Error{path + ": " + e.what()};
  }
  if (!root.IsMap()) return Error{path + ": expected a mapping of keys at the top level"};
  const Reader r(path);
  SweepSpec s;
  s.path = path;
  for (const auto& kv : root) {
    if (auto st = r.unknown(kv.first, kTopKeys); !st) return st.error();
  }
  for (const YAML::Node& m : {root, root["grid"], root["models"]})
    if (auto st = check_unique_keys(path, m); !st) return st.error();
  if (Status st = read_scalars(r, root, s); !st) return st.error();
  const Env& env = *find_env(s.env);
  std::vector<YAML::Node> model_nodes;
  if (Status st = read_models(r, root, s, model_nodes); !st) return st.error();
  if (Status st = read_methods(r, root, env, s); !st) return st.error();
  if (check_models)
    if (Status st = load_models(r, model_nodes, env, s); !st) return st.error();
  if (Status st = read_grid(r, root, env, s); !st) return st.error();
  for (const SweepPoint& p : s.points)
    for (const SweepRun& run : s.runs)
      if (auto st = method_applies(*run.method, env.spec(), p.agents); !st)
        return r.at(root["grid"] ? root["grid"] : root,
                    "grid point (agents " + std::to_string(p.agents) + "), method " +
                        run.method->name() + ": " + st.error().message);
  return s;
}

EvalConfig SweepSpec::config(int point, int run) const {
  EvalConfig cfg = base;
  cfg.scene = points[point].scene;
  cfg.policy.method = runs[run].method;
  for (const SweepModel& m : models)
    if (m.name == runs[run].model && runs[run].method->learned())
      cfg.policy.baseline = m.baseline.get();
  return cfg;
}

bool SweepModel::serves(const Method& m) const {
  if (const LearnedMethod* kind = find_learned_method(name)) return &m == kind;
  return m.uses_cam();
}

bool SweepSpec::traced(int point, int case_index) const {
  if (std::find(trace_cases.begin(), trace_cases.end(), case_index) == trace_cases.end())
    return false;
  return trace_agents.empty() || std::find(trace_agents.begin(), trace_agents.end(),
                                           points[point].agents) != trace_agents.end();
}

std::string sweep_episode_header() {
  return "point,env,setting,agents,min_obstacles,size,density,method,model,case,case_seed,"
         "obstacles,steps,"
         "safety_rate,reward,success_rate,collisions";
}

std::string sweep_episode_row(const SweepSpec& s, int point, int run, int case_index,
                              uint64_t case_seed, int obstacles, int steps,
                              const EpisodeMetrics& m) {
  const SweepPoint& p = s.points[point];
  const SweepRun& r = s.runs[run];
  std::ostringstream o;
  o << point << ',' << s.env << ',' << s.setting << ',' << p.agents << ',' << p.obstacles << ','
    << p.size << ',' << fmt_g(p.density) << ',' << r.method->name() << ',' << r.model << ','
    << case_index << ',' << case_seed << ',' << obstacles << ',' << steps << ','
    << fmt6(m.safety_rate) << ',' << fmt6(m.reward) << ',' << fmt6(m.success_rate) << ','
    << m.collisions;
  return o.str();
}

Result<SweepRow> parse_sweep_row(const SweepSpec& s, const std::string& line) {
  const std::vector<std::string> f = split_csv(line);
  if (static_cast<int>(f.size()) != kRowFields) {
    return Error{"expected " + std::to_string(kRowFields) + " fields, got " +
                 std::to_string(f.size())};
  }
  SweepRow row;
  row.line = line;
  try {
    row.point = std::stoi(f[0]);
    row.case_index = std::stoi(f[9]);
  } catch (const std::exception&) {
    return Error{"the point and case fields must be integers"};
  }
  if (row.point < 0 || row.point >= static_cast<int>(s.points.size())) {
    return Error{"point " + f[0] + " is not a point of this sweep"};
  }
  const SweepPoint& p = s.points[row.point];
  if (f[1] != s.env || f[2] != s.setting || f[3] != std::to_string(p.agents) ||
      f[4] != std::to_string(p.obstacles) || f[5] != std::to_string(p.size) ||
      f[6] != fmt_g(p.density)) {
    return Error{"its env, setting and grid values are not those of point " + f[0] +
                 " of this sweep"};
  }
  row.run = -1;
  for (size_t k = 0; k < s.runs.size(); ++k) {
    if (f[7] == s.runs[k].method->name() && f[8] == s.runs[k].model) row.run = static_cast<int>(k);
  }
  if (row.run < 0)
    return Error{"method '" + f[7] + "' with model '" + f[8] + "' is not a run of this sweep"};
  if (row.case_index < 0 || row.case_index >= s.base.cases ||
      f[10] != std::to_string(s.base.seed + row.case_index)) {
    return Error{"case " + f[9] + " (seed " + f[10] + ") is not a case of this sweep"};
  }
  for (int k = 11; k < kRowFields; ++k) {
    char* end = nullptr;
    std::strtod(f[k].c_str(), &end);
    if (f[k].empty() || *end != '\0')
      return Error{"field " + std::to_string(k + 1) + " is not a number"};
  }
  return row;
}

namespace {

// one (point, run) of a summary
struct SummaryGroup {
  int point = 0, run = 0;
  size_t episodes = 0;
  MeanStd safety, reward, success, collisions;
  double steps = 0, obstacles = 0;
};

// rows grouped by (point, run) in canonical order, from the values as printed
std::vector<SummaryGroup> summarise(const std::vector<SweepRow>& rows) {
  std::map<std::pair<int, int>, std::map<int, std::vector<double>>> groups;
  for (const SweepRow& row : rows) {
    const std::vector<std::string> f = split_csv(row.line);
    std::vector<double> v;
    for (int k = 11; k < kRowFields; ++k) v.push_back(std::strtod(f[k].c_str(), nullptr));
    groups[{row.point, row.run}][row.case_index] = v;
  }
  std::vector<SummaryGroup> out;
  for (const auto& [key, cases] : groups) {
    // value columns: 0 obstacles, 1 steps, 2 safety, 3 reward, 4 success, 5 collisions
    std::vector<std::vector<double>> col(6);
    for (const auto& [k, v] : cases) {
      for (int c = 0; c < 6; ++c) col[c].push_back(v[c]);
    }
    out.push_back({key.first, key.second, cases.size(), mean_std(col[2]), mean_std(col[3]),
                   mean_std(col[4]), mean_std(col[5]), mean_std(col[1]).mean,
                   mean_std(col[0]).mean});
  }
  return out;
}

}  // namespace

std::string sweep_summary(const SweepSpec& s, const std::vector<SweepRow>& rows) {
  std::ostringstream o;
  o << "point,env,setting,agents,min_obstacles,size,density,method,model,episodes,safety_rate_mean,"
       "safety_rate_std,reward_mean,reward_std,success_rate_mean,success_rate_std,collisions_mean,"
       "collisions_std,"
       "steps_mean,obstacles_mean\n";
  for (const SummaryGroup& g : summarise(rows)) {
    const SweepPoint& p = s.points[g.point];
    const SweepRun& r = s.runs[g.run];
    o << g.point << ',' << s.env << ',' << s.setting << ',' << p.agents << ',' << p.obstacles << ','
      << p.size << ',' << fmt_g(p.density) << ',' << r.method->name() << ',' << r.model << ','
      << g.episodes << ',' << fmt6(g.safety.mean) << ',' << fmt6(g.safety.std) << ','
      << fmt6(g.reward.mean) << ',' << fmt6(g.reward.std) << ',' << fmt6(g.success.mean) << ','
      << fmt6(g.success.std) << ',' << fmt6(g.collisions.mean) << ',' << fmt6(g.collisions.std)
      << ',' << fmt6(g.steps) << ',' << fmt6(g.obstacles) << '\n';
  }
  return o.str();
}

std::string sweep_summary_markdown(const SweepSpec& s, const std::vector<SweepRow>& rows) {
  std::ostringstream o;
  o << "# " << s.env << ", " << s.setting << " setting\n\n"
    << "| agents | min obstacles | map | method | model | episodes | safety rate | reward | "
       "success rate | collisions | steps | obstacles |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const SummaryGroup& g : summarise(rows)) {
    const SweepPoint& p = s.points[g.point];
    const SweepRun& r = s.runs[g.run];
    std::snprintf(buf, sizeof buf,
                  "| %d | %s | %dx%d | %s | %s | %zu | %.5f +- %.5f | %.3f +- %.3f | %.3f +- %.3f "
                  "| %.2f | %.1f | %.1f |\n",
                  p.agents, p.obstacles >= 0 ? std::to_string(p.obstacles).c_str() : "-", p.size,
                  p.size, r.method->name(), r.model.empty() ? "-" : r.model.c_str(), g.episodes,
                  g.safety.mean, g.safety.std, g.reward.mean, g.reward.std, g.success.mean,
                  g.success.std, g.collisions.mean, g.steps, g.obstacles);
    o << buf;
  }
  return o.str();
}

}  // namespace camx::run
