#include "core/io/safetensors.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/input_file.h"
#include "core/io/output_file.h"

namespace camx {

static_assert(std::endian::native == std::endian::little, "camx assumes a little-endian host");

namespace {

int dtype_size(const std::string& dtype) {
  static const std::map<std::string, int> sizes = {
      {"F64", 8}, {"F32", 4}, {"F16", 2},  {"BF16", 2}, {"I64", 8}, {"I32", 4}, {"I16", 2},
      {"I8", 1},  {"U8", 1},  {"BOOL", 1}, {"U16", 2},  {"U32", 4}, {"U64", 8}};
  auto it = sizes.find(dtype);
  return it == sizes.end() ? 0 : it->second;
}

Error fail(const std::string& path, const std::string& what) { return Error{path + ": " + what}; }

}  // namespace

int64_t Tensor::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

namespace {

// one tensor's entry of the header (key: value) over the data section => t and its byte range
// [b, e) in the section
Status read_entry(const std::string& path, const std::string& key, const nlohmann::json& v,
                  const char* data, uint64_t data_size, Tensor& t, uint64_t& b, uint64_t& e) {
  if (!v.is_object() || !v.contains("dtype") || !v.contains("shape") ||
      !v.contains("data_offsets")) {
    return fail(path, "key '" + key + "': expected an object with dtype, shape and data_offsets");
  }
  if (!v["dtype"].is_string()) return fail(path, "key '" + key + "': dtype must be a string");
  t.dtype = v["dtype"].get<std::string>();
  const int esize = dtype_size(t.dtype);
  if (esize == 0) return fail(path, "key '" + key + "': unknown dtype '" + t.dtype + "'");
  if (!v["shape"].is_array()) return fail(path, "key '" + key + "': shape must be an array");
  int64_t numel = 1;
  for (const auto& d : v["shape"]) {
    if (!d.is_number_unsigned() || d.get<uint64_t>() > (1ull << 40)) {
      return fail(path, "key '" + key + "': shape entries must be non-negative integers");
    }
    t.shape.push_back(d.get<int64_t>());
    numel *= t.shape.back();
    if (numel > (1ll << 40)) return fail(path, "key '" + key + "': shape is too large");
  }
  const auto& off = v["data_offsets"];
  if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() ||
      !off[1].is_number_unsigned()) {
    return fail(path, "key '" + key + "': data_offsets must be two non-negative integers");
  }
  b = off[0].get<uint64_t>();
  e = off[1].get<uint64_t>();
  if (b > e) return fail(path, "key '" + key + "': data_offsets begin after they end");
  if (e > data_size) {
    return fail(path, "key '" + key + "': truncated: data ends at byte " + std::to_string(e) +
                          " of the data section but the file holds only " +
                          std::to_string(data_size));
  }
  if (e - b != static_cast<uint64_t>(numel) * esize) {
    return fail(path, "key '" + key + "': header says " + std::to_string(e - b) +
                          " bytes but dtype " + t.dtype + " and its shape need " +
                          std::to_string(numel * esize));
  }
  if (t.dtype == "F32") {
    t.data.resize(numel);
    if (numel > 0) std::memcpy(t.data.data(), data + b, e - b);
  } else if (t.dtype == "I64") {
    t.ints.resize(numel);
    if (numel > 0) std::memcpy(t.ints.data(), data + b, e - b);
  }
  return Ok{};
}

// the tensors' byte ranges neither overlap nor leave holes in the data section
Status check_ranges(const std::string& path,
                    const std::vector<std::pair<uint64_t, uint64_t>>& ranges,
                    const std::vector<std::string>& range_keys, uint64_t data_size) {
  // byte ranges must not overlap (a header that reuses bytes lies about its tensors)
  std::vector<size_t> order(ranges.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ranges[a] < ranges[b]; });
  for (size_t i = 1; i < order.size(); ++i) {
    if (ranges[order[i]].first < ranges[order[i - 1]].second) {
      return fail(path, "key '" + range_keys[order[i]] + "': data_offsets overlap those of '" +
                            range_keys[order[i - 1]] + "'");
    }
  }
  // ... and cover the data section without holes, as the format requires: bytes no tensor
  // claims mean a damaged or concatenated file
  uint64_t covered = 0;
  for (size_t i : order) {
    if (ranges[i].first != covered)
      return fail(path, "key '" + range_keys[i] + "': its data begins at byte " +
                            std::to_string(ranges[i].first) + " of the data section, after " +
                            std::to_string(ranges[i].first - covered) + " bytes no tensor holds");
    covered = ranges[i].second;
  }
  if (covered != data_size)
    return fail(path, std::to_string(data_size - covered) +
                          " bytes after the last tensor's data (a damaged or concatenated file)");
  return Ok{};
}

}  // namespace

Result<TensorFile> read_safetensors(const std::string& path) {
  if (auto st = check_input_file(path, "model file", kMaxModelBytes); !st) return st.error();
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path, std::string("cannot open model file: ") + std::strerror(errno));
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return fail(path, "read error");
  const uint64_t size = bytes.size();
  if (size < 8) return fail(path, "truncated: shorter than the 8-byte safetensors header length");
  // torch.save writes a zip archive: say so, and how to convert it
  if (std::memcmp(bytes.data(), "PK\x03\x04", 4) == 0)
    return fail(path,
                "a zip archive, as torch.save writes (a PyTorch .pt file), not a safetensors "
                "file: convert a state_dict with the Python module, camx.save_model(OUT, "
                "torch.load(FILE), ENV, threshold=T)");
  uint64_t header_len = 0;
  std::memcpy(&header_len, bytes.data(), 8);
  if (header_len > size - 8) {
    return fail(path, "truncated or not a safetensors file: header length " +
                          std::to_string(header_len) + " exceeds the file size " +
                          std::to_string(size));
  }
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + 8 + header_len);
  } catch (const nlohmann::json::exception& e) {
    return fail(path, std::string("header is not valid JSON: ") + e.what());
  }
  if (!header.is_object()) return fail(path, "header is not a JSON object");

  const uint64_t data_begin = 8 + header_len;
  const uint64_t data_size = size - data_begin;
  TensorFile file;
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  std::vector<std::string> range_keys;
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    if (key == "__metadata__") {
      if (!v.is_object()) return fail(path, "key '__metadata__': expected an object of strings");
      for (auto m = v.begin(); m != v.end(); ++m) {
        if (!m.value().is_string()) {
          return fail(path, "key '__metadata__." + m.key() + "': expected a string value");
        }
        file.metadata[m.key()] = m.value().get<std::string>();
      }
      continue;
    }
    Tensor t;
    uint64_t b = 0, e = 0;
    if (Status st = read_entry(path, key, v, bytes.data() + data_begin, data_size, t, b, e); !st)
      return st.error();
    ranges.emplace_back(b, e);
    range_keys.push_back(key);
    file.tensors.emplace(key, std::move(t));
  }
  if (Status st = check_ranges(path, ranges, range_keys, data_size); !st) return st.error();
  return file;
}

Status write_safetensors(const std::string& path, const TensorFile& file) {
  nlohmann::json header = nlohmann::json::object();
  uint64_t offset = 0;
  for (const auto& [key, t] : file.tensors) {
    const bool f32 = t.dtype == "F32" && static_cast<int64_t>(t.data.size()) == t.numel();
    const bool i64 = t.dtype == "I64" && static_cast<int64_t>(t.ints.size()) == t.numel();
    if (!f32 && !i64) {
      return Error{path + ": key '" + key +
                   "': only F32 or I64 tensors with matching data are written"};
    }
    const uint64_t n = f32 ? t.data.size() * sizeof(float) : t.ints.size() * sizeof(int64_t);
    header[key] = {{"dtype", t.dtype}, {"shape", t.shape}, {"data_offsets", {offset, offset + n}}};
    offset += n;
  }
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  std::string text = header.dump();
  // pad the header with spaces so the data section is 8-byte aligned
  while ((text.size() + 8) % 8 != 0) text.push_back(' ');
  const uint64_t header_len = text.size();

  auto out = AtomicFile::create(path);
  if (!out) return out.error();
  if (Status st = out->write(&header_len, 8); !st) return st;
  if (Status st = out->write(text.data(), text.size()); !st) return st;
  for (const auto& [key, t] : file.tensors) {
    const Status st = t.dtype == "F32" ? out->write(t.data.data(), t.data.size() * sizeof(float))
                                       : out->write(t.ints.data(), t.ints.size() * sizeof(int64_t));
    if (!st) return st;
  }
  return out->commit();
}

}  // namespace camx
