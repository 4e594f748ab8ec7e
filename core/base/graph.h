// Egocentric graphs of a swarm: every agent's incoming edges (neighbour -> ego) in CSR form.
#pragma once

#include <cstdint>
#include <vector>

namespace camx {

// goal edges (one goal -> agent edge per agent) feed only the learned baselines' networks
enum EdgeType : uint8_t { kAgentEdge = 0, kObstacleEdge = 1, kGoalEdge = 2 };

struct SwarmGraph {
  int n_agents = 0;
  int edge_dim = 0;  // E
  int n_edges = 0;
  std::vector<int> offset;     // (n_agents + 1): agent i owns edges [offset[i], offset[i+1])
  std::vector<int> source;     // (n_edges) sender: agent index or obstacle index, by type
  std::vector<uint8_t> type;   // (n_edges) EdgeType
  std::vector<float> feature;  // (n_edges x E)
  bool features = true;        // false: the edges without their features (Env::build_topology);
                               // feature is not filled

  int edges_of(int agent) const { return offset[agent + 1] - offset[agent]; }
};

// Subgraphs of one agent's graph, each a list of that agent's local edge indices.
struct Subgraphs {
  int count = 0;
  std::vector<int> offset;  // (count + 1)
  std::vector<int> edge;    // (offset[count]) local edge indices, ascending within a subgraph

  void clear() {
    count = 0;
    offset.assign(1, 0);
    edge.clear();
  }
  int size(int s) const { return offset[s + 1] - offset[s]; }
};

}  // namespace camx
