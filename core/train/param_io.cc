#include "core/train/param_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace camx {

const std::string* StateMeta::get(const std::string& key) const {
  auto it = f_.metadata.find(key);
  return it == f_.metadata.end() ? nullptr : &it->second;
}

int64_t StateMeta::integer(const std::string& key) {
  const std::string* v = get(key);
  char* end = nullptr;
  const long long x = v ? std::strtoll(v->c_str(), &end, 10) : 0;
  if (!v || end == v->c_str() || *end != '\0' || x < 0) {
    if (error_.empty())
      error_ = path_ + ": metadata '" + key + "': expected a non-negative integer";
    return 0;
  }
  return x;
}

double StateMeta::real(const std::string& key) {
  const std::string* v = get(key);
  char* end = nullptr;
  const double x = v ? std::strtod(v->c_str(), &end) : 0;
  if (!v || end == v->c_str() || *end != '\0' || !std::isfinite(x)) {
    if (error_.empty()) error_ = path_ + ": metadata '" + key + "': expected a finite number";
    return 0;
  }
  return x;
}

Status check_state_header(const TensorFile& f, const std::string& path, const std::string& format,
                          const std::vector<std::pair<std::string, std::string>>& fingerprint) {
  auto it = f.metadata.find("format");
  if (it == f.metadata.end() || it->second != format)
    return Error{path + ": not a camx training state (metadata 'format' is not " + format + ")"};
  for (const auto& [key, value] : fingerprint) {
    auto was = f.metadata.find("config." + key);
    if (was == f.metadata.end() || was->second != value)
      return Error{path + ": the run was started with " + key + " = " +
                   (was == f.metadata.end() ? std::string("(none)") : was->second) +
                   " but the config now says " + value + "; resume with the original config"};
  }
  // and a key the run was started with that the config no longer gives (the keys that enter
  // the fingerprint only away from their defaults)
  for (const auto& [meta, value] : f.metadata) {
    if (meta.rfind("config.", 0) != 0) continue;
    const std::string key = meta.substr(7);
    if (std::none_of(fingerprint.begin(), fingerprint.end(),
                     [&](const auto& kv) { return kv.first == key; }))
      return Error{path + ": the run was started with " + key + " = " + value +
                   " but the config now leaves it at its default; resume with the original config"};
  }
  return Ok{};
}

std::string exact_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace camx
