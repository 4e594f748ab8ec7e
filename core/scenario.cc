#include "core/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace camx {

namespace {

std::string where(const std::string& path, const YAML::Mark& mark) {
  return path + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

template <class T>
Status read_scalar(const std::string& path, const YAML::Node& node, const std::string& key,
                   const char* expected, std::optional<T>& out) {
  if (!node.IsScalar()) {
    return Error{where(path, node.Mark()) + ": key '" + key + "': expected " + expected};
  }
  try {
    out = node.as<T>();
  } catch (const YAML::Exception&) {
    return Error{where(path, node.Mark()) + ": key '" + key + "': expected " + expected +
                 ", got '" + node.Scalar() + "'"};
  }
  return Ok{};
}

}  // namespace

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> keys = {
      "env",  "setting",   "agents",     "obstacles", "size",    "density", "cases",
      "seed", "candidates", "max_steps", "method",    "model",   "out",     "threads"};
  return keys;
}

std::string nearest_key(const std::string& key, const std::vector<std::string>& valid) {
  std::string best;
  size_t best_d = 0;
  for (const auto& v : valid) {
    const size_t d = edit_distance(key, v);
    if (best.empty() || d < best_d) {
      best = v;
      best_d = d;
    }
  }
  return best_d <= std::max<size_t>(2, key.size() / 3) ? best : "";
}

Result<ScenarioFile> read_scenario(const std::string& path) {
  std::ifstream probe(path);
  if (!probe) return Error{path + ": cannot open scenario file"};
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    return Error{where(path, e.mark) + ": YAML syntax error: " + e.msg};
  } catch (const YAML::Exception& e) {
    return Error{path + ": " + e.what()};
  }
  if (!root.IsMap()) return Error{path + ": expected a mapping of scenario keys at the top level"};

  ScenarioFile s;
  s.path = path;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    Status st = Ok{};
    if (key == "env") st = read_scalar(path, v, key, "an env name", s.env);
    else if (key == "setting") st = read_scalar(path, v, key, "a setting name", s.setting);
    else if (key == "model") st = read_scalar(path, v, key, "a model path", s.model);
    else if (key == "out") st = read_scalar(path, v, key, "an output directory", s.out);
    else if (key == "method") st = read_scalar(path, v, key, "a method name", s.method);
    else if (key == "agents") st = read_scalar(path, v, key, "an integer", s.agents);
    else if (key == "obstacles") st = read_scalar(path, v, key, "an integer", s.obstacles);
    else if (key == "size") st = read_scalar(path, v, key, "an integer", s.size);
    else if (key == "cases") st = read_scalar(path, v, key, "an integer", s.cases);
    else if (key == "candidates") st = read_scalar(path, v, key, "an integer", s.candidates);
    else if (key == "max_steps") st = read_scalar(path, v, key, "an integer", s.max_steps);
    else if (key == "threads") st = read_scalar(path, v, key, "an integer", s.threads);
    else if (key == "density") st = read_scalar(path, v, key, "a number", s.density);
    else if (key == "seed") st = read_scalar(path, v, key, "a non-negative integer", s.seed);
    else {
      const std::string near = nearest_key(key, scenario_keys());
      return Error{where(path, kv.first.Mark()) + ": unknown key '" + key + "'" +
                   (near.empty() ? "" : " (did you mean '" + near + "'?)")};
    }
    if (!st) return st.error();
  }
  if (s.model && !s.model->empty() && std::filesystem::path(*s.model).is_relative()) {
    s.model = (std::filesystem::path(path).parent_path() / *s.model).lexically_normal().string();
  }
  return s;
}

}  // namespace camx
