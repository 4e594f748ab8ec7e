// Graph decomposition (SPEC section 3): an agent's graph split into subgraphs within the
// training distribution (at most 2 agent edges and 9 obstacle edges each).
#pragma once

#include <cstdint>

#include "core/base/graph.h"
#include "core/base/rng.h"

namespace camx {

enum class Decomposition { kRandom, kNone };

struct DecomposeLimits {
  int max_agents = 2;           // k_a ~ U{0..max_agents}
  int max_obstacles = 9;        // k_o ~ U{1..max_obstacles}
  bool one_agent_each = false;  // instead: one subgraph per agent edge (UR5), no draws
};

// Random decomposition: subgraphs are drawn until every edge appears in at least one; a draw
// equal to an earlier subgraph is dropped (its scores would equal that one's).
// An agent without edges gets one empty subgraph.
void decompose_random(const uint8_t* type, int n_edges, const DecomposeLimits& limits, Stream& rng,
                      Subgraphs& out, std::vector<int>& scratch);

// No decomposition: one subgraph holding every edge.
void decompose_none(int n_edges, Subgraphs& out);

// Appends src's subgraphs to dst with every edge index shifted (to stack several agents'
// subgraphs over one run of edges).
void append_subgraphs(Subgraphs& dst, const Subgraphs& src, int shift);

}  // namespace camx
