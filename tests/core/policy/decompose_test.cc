#include "core/policy/decompose.h"

#include <gtest/gtest.h>

#include <set>

namespace camx {

TEST(Decompose, RandomCoversEveryEdgeWithinTheTrainingBounds) {
  Stream rng(1, 0, 0, 0, StreamPurpose::kDecompose);
  std::vector<int> scratch;
  Subgraphs sg;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n_a = static_cast<int>(rng.below(12)), n_o = static_cast<int>(rng.below(25));
    std::vector<uint8_t> type;
    for (int i = 0; i < n_a + n_o; ++i) type.push_back(kObstacleEdge);
    // interleave the types so that local indices are mixed
    for (int i = 0; i < n_a; ++i) type[rng.below(n_a + n_o)] = kAgentEdge;
    int agents = 0;
    for (uint8_t t : type) agents += t == kAgentEdge;
    const int obstacles = n_a + n_o - agents;
    decompose_random(type.data(), n_a + n_o, DecomposeLimits{}, rng, sg, scratch);
    ASSERT_GE(sg.count, 1);
    std::set<int> seen;
    for (int s = 0; s < sg.count; ++s) {
      int a = 0, o = 0;
      for (int r = sg.offset[s]; r < sg.offset[s + 1]; ++r) {
        const int e = sg.edge[r];
        ASSERT_GE(e, 0);
        ASSERT_LT(e, n_a + n_o);
        if (r > sg.offset[s]) {
          ASSERT_LT(sg.edge[r - 1], e) << "edges sorted and distinct";
        }
        (type[e] == kAgentEdge ? a : o)++;
        seen.insert(e);
      }
      ASSERT_LE(a, 2);
      ASSERT_LE(o, 9);
      if (obstacles > 0) {
        ASSERT_GE(o, 1) << "k_o is at least 1 when obstacles exist";
      }
    }
    ASSERT_EQ(static_cast<int>(seen.size()), n_a + n_o) << "every edge appears in a subgraph";
    std::set<std::vector<int>> distinct;
    for (int s = 0; s < sg.count; ++s) {
      distinct.emplace(sg.edge.begin() + sg.offset[s], sg.edge.begin() + sg.offset[s + 1]);
    }
    ASSERT_EQ(static_cast<int>(distinct.size()), sg.count) << "no subgraph drawn twice";
  }
}

TEST(Decompose, EmptyGraphGivesOneEmptySubgraphAndNoneKeepsEverything) {
  Stream rng(1, 0, 0, 0, StreamPurpose::kDecompose);
  std::vector<int> scratch;
  Subgraphs sg;
  decompose_random(nullptr, 0, DecomposeLimits{}, rng, sg, scratch);
  EXPECT_EQ(sg.count, 1);
  EXPECT_EQ(sg.size(0), 0);
  decompose_none(5, sg);
  EXPECT_EQ(sg.count, 1);
  EXPECT_EQ(sg.edge, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(Decompose, SameStreamSameSubgraphs) {
  std::vector<uint8_t> type = {0, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 1, 1, 1, 1, 0};
  std::vector<int> scratch;
  Subgraphs a, b;
  Stream r1(3, 4, 5, 6, StreamPurpose::kDecompose), r2(3, 4, 5, 6, StreamPurpose::kDecompose);
  decompose_random(type.data(), static_cast<int>(type.size()), DecomposeLimits{}, r1, a, scratch);
  decompose_random(type.data(), static_cast<int>(type.size()), DecomposeLimits{}, r2, b, scratch);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.edge, b.edge);
  EXPECT_GT(a.count, 1);
}

}  // namespace camx
