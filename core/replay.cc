#include "core/replay.h"

#include <cassert>

namespace camx {

int relabel(AgentTrajectory& t) {
  const int n = static_cast<int>(t.danger.size());
  assert(static_cast<int>(t.feasible.size()) == n);
  int changed = 0;
  for (int s = n - 1; s >= 1; --s) {
    if (t.danger[s] && !t.feasible[s] && !t.danger[s - 1]) {
      t.danger[s - 1] = 1;
      ++changed;
    }
  }
  return changed;
}

void ReplayBuffer::push(GraphSample s) {
  if (capacity_ == 0) return;
  if (items_.size() == capacity_) items_.pop_front();
  items_.push_back(std::move(s));
}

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

std::vector<size_t> draw_indices(size_t size, int n, Stream& rng) {
  std::vector<size_t> idx;
  if (size == 0) return idx;
  for (int i = 0; i < n; ++i) {
    idx.push_back(static_cast<size_t>(rng.uniform_double() * static_cast<double>(size)) % size);
  }
  return idx;
}

}  // namespace camx
