// Reading and writing .safetensors files: an 8-byte little-endian header length, a JSON header
// naming every tensor's dtype, shape and byte range, then the raw little-endian tensor data.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace camx {

struct Tensor {
  std::string dtype;           // safetensors dtype name, e.g. "F32"
  std::vector<int64_t> shape;  // row-major
  std::vector<float> data;     // filled for F32 tensors, prod(shape) values
  std::vector<int64_t> ints;   // filled for I64 tensors, prod(shape) values

  int64_t numel() const;
};

struct TensorFile {
  std::map<std::string, Tensor> tensors;
  std::map<std::string, std::string> metadata;  // the "__metadata__" object
};

// Parses a safetensors file; every structural problem (truncation, a header that lies about
// sizes or offsets, overlapping ranges, unknown dtypes) is an error naming the file and key.
Result<TensorFile> read_safetensors(const std::string& path);

// Writes F32 and I64 tensors atomically: a temporary file in the same directory, then rename.
Status write_safetensors(const std::string& path, const TensorFile& file);

}  // namespace camx
