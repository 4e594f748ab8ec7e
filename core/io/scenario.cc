#include "core/io/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/io/input_file.h"
#include "core/io/yaml_keys.h"

namespace camx {

namespace {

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

template <class Options>
std::vector<std::string> keys_of() {
  std::vector<std::string> k;
  Options o;
  Options::visit([&](const char* key, const char*, auto&) { k.push_back(key); }, o);
  return k;
}

}  // namespace

std::string file_position(const std::string& path, int line, int column) {
  return path + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1);
}

void EvalOptions::merge(const EvalOptions& over) {
  visit(
      [](const char*, const char*, auto& dst, const auto& src) {
        if (src) dst = src;
      },
      *this, over);
}

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> keys = keys_of<EvalOptions>();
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

Status check_unique_keys(const std::string& path, const YAML::Node& map) {
  if (!map.IsMap()) return Ok{};
  std::map<std::string, int> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) continue;
    const std::string key = kv.first.Scalar();
    auto [it, fresh] = seen.emplace(key, kv.first.Mark().line + 1);
    if (!fresh)
      return Error{where(path, kv.first.Mark()) + ": key '" + key +
                   "' is given twice (first at line " + std::to_string(it->second) + ")"};
  }
  return Ok{};
}

Result<YAML::Node> load_key_mapping(const std::string& path, const char* what) {
  if (auto st = check_input_file(path, what, kMaxConfigBytes); !st) return st.error();
  std::ifstream probe(path);
  if (!probe) return Error{path + ": cannot open " + what};
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    return Error{where(path, e.mark) + ": YAML syntax error: " + e.msg};
  } catch (const YAML::Exception& e) {
    return Error{path + ": " + e.what()};
  }
  if (!root.IsMap()) return Error{path + ": expected a mapping of keys at the top level"};
  if (auto st = check_unique_keys(path, root); !st) return st.error();
  return root;
}

template <class Options>
Result<Options> read_options(const std::string& path, const char* what) {
  auto loaded = load_key_mapping(path, what);
  if (!loaded) return loaded.error();
  const YAML::Node& root = *loaded;
  Options s;
  Status st = read_each_key(path, root, keys_of<Options>(),
                            [&](const std::string& key, const YAML::Node& value, Status& read) {
                              bool known = false;
                              Options::visit(
                                  [&](const char* k, const char*, auto& field) {
                                    if (key != k) return;
                                    known = true;
                                    typename std::decay_t<decltype(field)>::value_type v{};
                                    read = read_scalar(path, value, key, v);
                                    if (read) field = v;
                                  },
                                  s);
                              return known;
                            });
  if (!st) return st.error();
  return s;
}

std::string path_in_file(const std::string& file, const std::string& p) {
  if (p.empty() || !std::filesystem::path(p).is_relative()) return p;
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

Result<EvalOptions> read_scenario(const std::string& path) {
  auto r = read_options<EvalOptions>(path, "scenario file");
  if (!r) return r.error();
  for (std::optional<std::string>* f : {&r->model, &r->urdf})
    if (*f) *f = path_in_file(path, **f);
  return r;
}

}  // namespace camx
