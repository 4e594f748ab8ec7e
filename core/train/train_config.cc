#include "core/train/train_config.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include "core/io/yaml_keys.h"
#include "core/train/param_io.h"

namespace camx {

const char* selection_name(Selection s) {
  return s == Selection::kSafety ? "safety" : "safety+success";
}

std::optional<Selection> parse_selection(const std::string& name) {
  for (Selection s : {Selection::kSafety, Selection::kSafetyAndSuccess})
    if (name == selection_name(s)) return s;
  return std::nullopt;
}

const std::vector<TrainKey>& train_keys() {
  static const std::vector<TrainKey> keys = [] {
    std::vector<TrainKey> k;
    TrainFile t;
    visit_train_keys(t, [&](TrainKey key, const auto& field) {
      using T = std::decay_t<decltype(field)>;
      key.kind = *key.range.expected ? key.range.expected : expected_kind<T>();
      k.push_back(key);
    });
    return k;
  }();
  return keys;
}

bool KeyRange::holds(double v) const {
  return std::isfinite(v) && (*expected == 0 || ((lo_open ? v > lo : v >= lo) && v <= hi));
}

const TrainKey& train_key(const std::string& name) {
  for (const TrainKey& k : train_keys())
    if (name == k.name) return k;
  std::abort();  // a name of the table only
}

namespace {

// an integer key's value: as a signed integer, or beyond its range as an unsigned one (seeds)
Status read_integer(const std::string& path, const YAML::Node& node, const char* key,
                    long double& v) {
  long long s = 0;
  if (read_scalar(path, node, key, s)) {
    v = static_cast<long double>(s);
    return Ok{};
  }
  unsigned long long u = 0;
  Status st = read_scalar(path, node, key, u);
  if (st) v = static_cast<long double>(u);
  return st;
}

// a key's value => field, within the key's range and the field's type
template <class T>
Status read_key(const std::string& path, const YAML::Node& node, const TrainKey& key, T& field) {
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
    return read_scalar(path, node, key.name, field);
  } else {
    long double v = 0;
    std::string text;
    if constexpr (std::is_floating_point_v<T>) {
      double d = 0;
      if (Status st = read_scalar(path, node, key.name, d); !st) return st;
      v = d;
      text = std::to_string(d);
    } else {
      // (the message's kind: "an integer", or "a non-negative integer" for unsigned fields)
      if (Status st = read_integer(path, node, key.name, v); !st) {
        T probe{};
        return read_scalar(path, node, key.name, probe);
      }
      text = node.Scalar();
    }
    const KeyRange& r = key.range;
    bool ok = r.holds(static_cast<double>(v));
    if constexpr (std::is_integral_v<T>)
      ok = ok && v >= static_cast<long double>(std::numeric_limits<T>::lowest()) &&
           v <= static_cast<long double>(std::numeric_limits<T>::max());
    if (!ok)
      return Error{where(path, node.Mark()) + ": key '" + key.name + "': expected " +
                   (*r.expected ? r.expected : expected_kind<T>()) + ", got " + text};
    field = static_cast<T>(v);
    return Ok{};
  }
}

std::vector<std::string> train_key_names() {
  std::vector<std::string> names;
  for (const TrainKey& k : train_keys()) names.push_back(k.name);
  return names;
}

}  // namespace

Result<TrainFile> read_train_config(const std::string& path) {
  auto loaded = load_key_mapping(path, "training config");
  if (!loaded) return loaded.error();
  TrainFile t;
  Status st = read_each_key(path, *loaded, train_key_names(),
                            [&](const std::string& name, const YAML::Node& value, Status& read) {
                              bool known = false;
                              visit_train_keys(t, [&](const TrainKey& key, auto& field) {
                                if (name != key.name) return;
                                known = true;
                                read = read_key(path, value, key, field);
                              });
                              if (known && read) t.given.insert(name);
                              return known;
                            });
  if (!st) return st.error();
  t.init = path_in_file(path, t.init);
  t.urdf = path_in_file(path, t.urdf);
  return t;
}

std::string train_key_text(const TrainConfig& c, const std::string& key) {
  TrainFile t;
  t.config = c;
  return train_key_text(t, key);
}

std::string train_key_text(const TrainFile& file, const std::string& key) {
  TrainFile t = file;
  std::string text;
  visit_train_keys(t, [&](const TrainKey& k, const auto& field) {
    using T = std::decay_t<decltype(field)>;
    if (key != k.name) return;
    if constexpr (std::is_same_v<T, std::string>)
      text = field;
    else if constexpr (std::is_same_v<T, bool>)
      text = field ? "true" : "false";
    else if constexpr (std::is_floating_point_v<T>)
      text = exact_text(field);
    else
      text = std::to_string(field);
  });
  return text;
}

}  // namespace camx
