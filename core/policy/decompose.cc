#include "core/policy/decompose.h"

#include <algorithm>

namespace camx {

void decompose_none(int n_edges, Subgraphs& out) {
  out.clear();
  for (int e = 0; e < n_edges; ++e) out.edge.push_back(e);
  out.offset.push_back(n_edges);
  out.count = 1;
}

void append_subgraphs(Subgraphs& dst, const Subgraphs& src, int shift) {
  const int base = dst.offset.back();
  for (int e : src.edge) dst.edge.push_back(e + shift);
  for (int g = 1; g <= src.count; ++g) dst.offset.push_back(base + src.offset[g]);
  dst.count += src.count;
}

void decompose_random(const uint8_t* type, int n_edges, const DecomposeLimits& limits, Stream& rng,
                      Subgraphs& out, std::vector<int>& scratch) {
  out.clear();
  if (limits.one_agent_each) {
    for (int e = 0; e < n_edges; ++e) {
      out.edge.push_back(e);
      out.offset.push_back(static_cast<int>(out.edge.size()));
    }
    out.count = n_edges;
    if (n_edges == 0) {
      out.offset.push_back(0);
      out.count = 1;
    }
    return;
  }
  // scratch layout: agent edges | obstacle edges | covered flags | picked
  scratch.assign(3 * static_cast<size_t>(n_edges), 0);
  int* agents = scratch.data();
  int n_a = 0, n_o = 0;
  for (int e = 0; e < n_edges; ++e) {
    if (type[e] == kAgentEdge) agents[n_a++] = e;
  }
  int* obstacles = agents + n_a;
  for (int e = 0; e < n_edges; ++e) {
    if (type[e] != kAgentEdge) obstacles[n_o++] = e;
  }
  int* covered = scratch.data() + n_edges;
  int uncovered = n_edges;
  // a bound that random rounds never reach in practice; past it the rest is added in order
  const int max_rounds = 64 * (n_edges + 1);
  int rounds = 0;
  do {
    const size_t first = out.edge.size();
    if (rounds < max_rounds) {
      const int k_a = std::min<int>(n_a, static_cast<int>(rng.below(limits.max_agents + 1)));
      const int k_o = std::min<int>(n_o, 1 + static_cast<int>(rng.below(limits.max_obstacles)));
      // partial Fisher-Yates: the first k entries of each list become the sample
      for (int i = 0; i < k_a; ++i) {
        std::swap(agents[i], agents[i + rng.below(n_a - i)]);
        out.edge.push_back(agents[i]);
      }
      for (int i = 0; i < k_o; ++i) {
        std::swap(obstacles[i], obstacles[i + rng.below(n_o - i)]);
        out.edge.push_back(obstacles[i]);
      }
    } else {
      int k_a = 0, k_o = 0;
      for (int e = 0; e < n_edges; ++e) {
        if (covered[e]) continue;
        int& k = type[e] == kAgentEdge ? k_a : k_o;
        const int cap = type[e] == kAgentEdge ? limits.max_agents : limits.max_obstacles;
        if (k < cap) {
          out.edge.push_back(e);
          ++k;
        }
      }
    }
    std::sort(out.edge.begin() + first, out.edge.end());
    ++rounds;
    // a draw equal to an earlier subgraph adds no edge and would score exactly as that one
    // does, so the min over subgraphs is the same without it
    const auto drawn = out.edge.begin() + static_cast<std::ptrdiff_t>(first);
    const auto size = out.edge.end() - drawn;
    bool repeat = false;
    for (int g = 0; g < out.count && !repeat; ++g) {
      repeat = out.size(g) == size &&
               std::equal(drawn, out.edge.end(), out.edge.begin() + out.offset[g]);
    }
    if (repeat) {
      out.edge.resize(first);
      continue;
    }
    for (size_t i = first; i < out.edge.size(); ++i) {
      if (!covered[out.edge[i]]) {
        covered[out.edge[i]] = 1;
        --uncovered;
      }
    }
    out.offset.push_back(static_cast<int>(out.edge.size()));
    ++out.count;
  } while (uncovered > 0);
}

}  // namespace camx
