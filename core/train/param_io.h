// A parameter set (any ParamSet: CamParams, RlNetParams, MlpParams) in a training state file:
// its arrays as tensors `prefix.000`, `prefix.001`, ... in the flat parameter order.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/base/result.h"
#include "core/io/safetensors.h"

namespace camx {

template <class P>
void put_params(TensorFile& file, const std::string& prefix, const P& p) {
  int k = 0;
  p.for_each([&](const auto& a) {
    char key[16];
    std::snprintf(key, sizeof key, ".%03d", k++);
    Tensor t{"F32", {static_cast<int64_t>(a.rows()), static_cast<int64_t>(a.cols())}, {}, {}};
    t.data.assign(a.data(), a.data() + a.size());
    file.tensors[prefix + key] = std::move(t);
  });
}

// the inverse, into a set of the right shapes; a missing or mis-sized array is an error naming
// the file and key
template <class P>
Status get_params(const TensorFile& file, const std::string& path, const std::string& prefix,
                  P& p) {
  int k = 0;
  std::string error;
  p.for_each([&](auto& a) {
    char key[16];
    std::snprintf(key, sizeof key, ".%03d", k++);
    if (!error.empty()) return;
    auto it = file.tensors.find(prefix + key);
    if (it == file.tensors.end() || it->second.dtype != "F32" || it->second.numel() != a.size()) {
      error = path + ": key '" + prefix + key + "': expected F32 with " + std::to_string(a.size()) +
              " values";
      return;
    }
    std::copy(it->second.data.begin(), it->second.data.end(), a.data());
  });
  if (!error.empty()) return Error{error};
  return Ok{};
}

// A training state's metadata read as numbers: the first problem is kept (error()) and every
// later read returns 0.
class StateMeta {
 public:
  StateMeta(const TensorFile& f, std::string path) : f_(f), path_(std::move(path)) {}
  const std::string* get(const std::string& key) const;
  int64_t integer(const std::string& key);  // a non-negative integer
  double real(const std::string& key);      // a finite number
  const std::string& error() const { return error_; }

 private:
  const TensorFile& f_;
  std::string path_, error_;
};

// the state's format tag and the configuration it was written with, against the run's
Status check_state_header(const TensorFile& f, const std::string& path, const std::string& format,
                          const std::vector<std::pair<std::string, std::string>>& fingerprint);

// a double as text that reads back exactly
std::string exact_text(double v);

}  // namespace camx
