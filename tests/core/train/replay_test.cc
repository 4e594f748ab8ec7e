#include "core/train/replay.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/base/graph.h"
#include "core/train/ring.h"

namespace camx {

TEST(Replay, RelabellingChainsBackThroughInfeasibleStates) {
  AgentTrajectory t;
  // transitions 0..5; transition 5 ends in danger; x_5 and x_4 had no admissible action,
  // x_3 had one: so transitions 4 and 3 become danger, 2 stays free
  t.danger = {0, 0, 0, 0, 0, 1};
  t.feasible = {1, 1, 1, 1, 0, 0};
  EXPECT_EQ(relabel(t), 2);
  EXPECT_EQ(t.danger, (std::vector<uint8_t>{0, 0, 0, 1, 1, 1}));
  // a feasible state stops the chain at once
  AgentTrajectory u;
  u.danger = {0, 0, 1};
  u.feasible = {0, 0, 1};
  EXPECT_EQ(relabel(u), 0);
  EXPECT_EQ(u.danger, (std::vector<uint8_t>{0, 0, 1}));
  // an infeasible state whose transition is free starts nothing
  AgentTrajectory v;
  v.danger = {0, 0, 0};
  v.feasible = {0, 0, 0};
  EXPECT_EQ(relabel(v), 0);
}

TEST(Replay, RecoveryLabelsFreeOnlyStepsThatLowerThePenetrationOutOfDanger) {
  // without recovery labels: the next state's danger
  EXPECT_EQ(transition_label(false, false, 0.2f, 0.0f), 0);
  EXPECT_EQ(transition_label(true, false, 0.2f, 0.1f), 1);
  EXPECT_EQ(transition_label(true, false, 0.0f, 0.1f), 1);
  // with them: out of danger and less deep => free
  EXPECT_EQ(transition_label(true, true, 0.2f, 0.1f), 0);
  // entering danger, standing still or going deeper stays danger
  EXPECT_EQ(transition_label(true, true, 0.0f, 0.1f), 1);
  EXPECT_EQ(transition_label(true, true, 0.2f, 0.2f), 1);
  EXPECT_EQ(transition_label(true, true, 0.2f, 0.25f), 1);
  EXPECT_EQ(transition_label(false, true, 0.2f, 0.0f), 0);
}

TEST(Replay, BuffersDropTheOldestAndBatchesKeepEveryGraph) {
  ReplayBuffer buf(3);
  for (int i = 0; i < 5; ++i) {
    GraphSample s;
    s.type.assign(i, kAgentEdge);
    s.feature.assign(static_cast<size_t>(i) * 2, static_cast<float>(i));
    s.action = {static_cast<float>(i)};
    buf.push(std::move(s));
  }
  ASSERT_EQ(buf.size(), 3u);
  EXPECT_EQ(buf.at(0).action[0], 2.0f);  // 0 and 1 were dropped
  EXPECT_EQ(buf.at(2).action[0], 4.0f);
  const GraphBatch b = make_graph_batch({&buf.at(0), &buf.at(2)}, 2, 1);
  EXPECT_EQ(b.n_graphs, 2);
  EXPECT_EQ(b.offset, (std::vector<int>{0, 2, 6}));
  EXPECT_EQ(b.feature.size(), 12u);
  EXPECT_EQ(b.action, (std::vector<float>{2.0f, 4.0f}));
  PairBuffer pairs(2);
  pairs.push(buf.at(0), buf.at(1));
  pairs.push(buf.at(1), buf.at(2));
  pairs.push(buf.at(2), buf.at(0));
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs.now(0).action[0], 3.0f);
  EXPECT_EQ(pairs.next(1).action[0], 2.0f);
}

TEST(Replay, DrawnIndicesAreInRangeAndReproducible) {
  Stream a(5, 1, 0, 0, StreamPurpose::kTrain), b(5, 1, 0, 0, StreamPurpose::kTrain);
  const auto x = draw_indices(17, 500, a), y = draw_indices(17, 500, b);
  EXPECT_EQ(x, y);
  std::vector<int> seen(17, 0);
  for (size_t i : x) {
    ASSERT_LT(i, 17u);
    seen[i] = 1;
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_TRUE(draw_indices(0, 5, a).empty());
}

// the one bounded buffer of the trainers' replays: item 0 the oldest, the oldest dropped at the
// bound, nothing kept with capacity 0
TEST(Ring, KeepsTheNewestCapacityItemsOldestFirst) {
  Ring<int> r(3);
  for (int k = 0; k < 5; ++k) r.push(k);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], 2);
  EXPECT_EQ(r.at(1), 3);
  EXPECT_EQ(r[2], 4);
  std::vector<int> seen(r.begin(), r.end());
  EXPECT_EQ(seen, (std::vector<int>{2, 3, 4}));
  Ring<int> none(0);
  none.push(1);
  EXPECT_TRUE(none.empty());
  r.clear();
  EXPECT_EQ(r.size(), 0u);
  EXPECT_EQ(r.capacity(), 3u);
}

}  // namespace camx
