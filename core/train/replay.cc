#include "core/train/replay.h"

#include <cassert>

namespace camx {

int relabel(std::vector<uint8_t>& danger, const std::vector<uint8_t>& feasible) {
  const int n = static_cast<int>(danger.size());
  assert(static_cast<int>(feasible.size()) == n);
  int changed = 0;
  for (int s = n - 1; s >= 1; --s) {
    if (danger[s] && !feasible[s] && !danger[s - 1]) {
      danger[s - 1] = 1;
      ++changed;
    }
  }
  return changed;
}

int relabel(AgentTrajectory& t) { return relabel(t.danger, t.feasible); }

void PairBuffer::push(GraphSample now, GraphSample next) {
  now_.push(std::move(now));
  next_.push(std::move(next));
}

GraphBatch make_graph_batch(const std::vector<const GraphSample*>& samples, int edge_dim,
                            int action_dim) {
  GraphBatch b;
  b.edge_dim = edge_dim;
  b.action_dim = action_dim;
  b.offset = {0};
  for (const GraphSample* s : samples) {
    assert(s->feature.size() == s->type.size() * static_cast<size_t>(edge_dim));
    assert(static_cast<int>(s->action.size()) == action_dim);
    b.feature.insert(b.feature.end(), s->feature.begin(), s->feature.end());
    b.type.insert(b.type.end(), s->type.begin(), s->type.end());
    b.action.insert(b.action.end(), s->action.begin(), s->action.end());
    b.offset.push_back(static_cast<int>(b.type.size()));
    ++b.n_graphs;
  }
  return b;
}

void put_buffer(TensorFile& file, const std::string& prefix, const ReplayBuffer& buf, int edge_dim,
                int action_dim) {
  Tensor offset{"I64", {static_cast<int64_t>(buf.size()) + 1}, {}, {0}};
  Tensor feature{"F32", {0, edge_dim}, {}, {}}, type{"I64", {0}, {}, {}};
  Tensor action{"F32", {static_cast<int64_t>(buf.size()), action_dim}, {}, {}};
  for (size_t i = 0; i < buf.size(); ++i) {
    const GraphSample& s = buf.at(i);
    feature.data.insert(feature.data.end(), s.feature.begin(), s.feature.end());
    type.ints.insert(type.ints.end(), s.type.begin(), s.type.end());
    action.data.insert(action.data.end(), s.action.begin(), s.action.end());
    offset.ints.push_back(static_cast<int64_t>(type.ints.size()));
  }
  feature.shape[0] = type.shape[0] = static_cast<int64_t>(type.ints.size());
  file.tensors[prefix + ".offset"] = std::move(offset);
  file.tensors[prefix + ".feature"] = std::move(feature);
  file.tensors[prefix + ".type"] = std::move(type);
  file.tensors[prefix + ".action"] = std::move(action);
}

Status get_buffer(const TensorFile& file, const std::string& path, const std::string& prefix,
                  int edge_dim, int action_dim, ReplayBuffer& buf) {
  auto find = [&](const std::string& name, const char* dtype) -> const Tensor* {
    auto it = file.tensors.find(prefix + "." + name);
    return it == file.tensors.end() || it->second.dtype != dtype ? nullptr : &it->second;
  };
  const Tensor *offset = find("offset", "I64"), *feature = find("feature", "F32"),
               *type = find("type", "I64"), *action = find("action", "F32");
  auto bad = [&](const std::string& what) { return Error{path + ": key '" + prefix + "." + what}; };
  if (!offset || !feature || !type || !action) return bad("*': missing or of the wrong dtype");
  const int64_t n = offset->numel() - 1;
  if (n < 0 || offset->ints[0] != 0) return bad("offset': expected edge offsets starting at 0");
  const int64_t edges = offset->ints.back();
  if (type->numel() != edges || feature->numel() != edges * edge_dim) {
    return bad("feature': expected " + std::to_string(edges) + " edges of " +
               std::to_string(edge_dim) + " values");
  }
  if (action->numel() != n * action_dim) {
    return bad("action': expected " + std::to_string(n) + " actions of " +
               std::to_string(action_dim) + " values");
  }
  buf.clear();
  for (int64_t i = 0; i < n; ++i) {
    const int64_t lo = offset->ints[i], hi = offset->ints[i + 1];
    if (lo > hi || hi > edges)
      return bad("offset': offsets must be non-decreasing and within the edges");
    GraphSample s;
    s.feature.assign(feature->data.begin() + lo * edge_dim, feature->data.begin() + hi * edge_dim);
    for (int64_t e = lo; e < hi; ++e) {
      if (type->ints[e] < 0 || type->ints[e] > 255)
        return bad("type': edge types must be in [0, 255]");
      s.type.push_back(static_cast<uint8_t>(type->ints[e]));
    }
    s.action.assign(action->data.begin() + i * action_dim,
                    action->data.begin() + (i + 1) * action_dim);
    buf.push(std::move(s));
  }
  return Ok{};
}

std::vector<size_t> draw_indices(size_t size, int n, Stream& rng) {
  std::vector<size_t> idx;
  if (size == 0) return idx;
  for (int i = 0; i < n; ++i) {
    idx.push_back(static_cast<size_t>(rng.uniform_double() * static_cast<double>(size)) % size);
  }
  return idx;
}

}  // namespace camx
