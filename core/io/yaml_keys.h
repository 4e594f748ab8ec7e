// What every YAML reader of keys does alike: the file checked and loaded as a mapping, each key
// once (yaml-cpp keeps whichever copy the lookup meets first, so a repeated key would silently
// lose a value), and a scalar read as a type with a message naming the file, line and key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/io/scenario.h"

namespace camx {

// "FILE:L:C: key 'cases' is given twice (first at line L0)"
Status check_unique_keys(const std::string& path, const YAML::Node& map);

// the file (a `what`, say "training config") checked as an input, parsed, a mapping at the top
// level with each key once
Result<YAML::Node> load_key_mapping(const std::string& path, const char* what);

// "FILE:L:C" of a node's mark
inline std::string where(const std::string& path, const YAML::Mark& mark) {
  return file_position(path, mark.line, mark.column);
}

// a scalar node read as T => out, or "FILE:L:C: key 'k': expected an integer, got 'x'"
template <class T>
Status read_scalar(const std::string& path, const YAML::Node& node, const std::string& key,
                   T& out) {
  const char* expected = expected_kind<T>();
  if (!node.IsScalar())
    return Error{where(path, node.Mark()) + ": key '" + key + "': expected " + expected};
  try {
    out = node.as<T>();
  } catch (const YAML::Exception&) {
    return Error{where(path, node.Mark()) + ": key '" + key + "': expected " + expected +
                 ", got '" + node.Scalar() + "'"};
  }
  return Ok{};
}

// For each key of a mapping in the file's order: read(key, value, status) reads it and returns
// whether it knows the key. The first status that is not ok is returned; a key read does not
// know gives "FILE:L:C: unknown key 'x' (did you mean 'y'?)", the nearest of `valid`.
template <class Read>
Status read_each_key(const std::string& path, const YAML::Node& map,
                     const std::vector<std::string>& valid, Read&& read) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      return Error{where(path, kv.first.Mark()) +
                   ": a key must be a plain name, not a list or a mapping"};
    const std::string key = kv.first.Scalar();
    Status st = Ok{};
    if (!read(key, kv.second, st)) {
      const std::string near = nearest_key(key, valid);
      return Error{where(path, kv.first.Mark()) + ": unknown key '" + key + "'" +
                   (near.empty() ? "" : " (did you mean '" + near + "'?)")};
    }
    if (!st) return st;
  }
  return Ok{};
}

}  // namespace camx
