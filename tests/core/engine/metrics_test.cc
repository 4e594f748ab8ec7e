#include "core/engine/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camx {

TEST(Metrics, FormulasOnAHandMadePath) {
  // 2 agents, 3 states (2 steps): agent 0 collides at state 1, agent 1 reaches its goal at 2
  EpisodeTally t(2);
  const uint8_t d0[] = {0, 0}, g0[] = {0, 0};
  const uint8_t d1[] = {1, 0}, g1[] = {0, 0};
  const uint8_t d2[] = {0, 0}, g2[] = {0, 1};
  EXPECT_FALSE(t.observe(d0, g0));
  EXPECT_FALSE(t.observe(d1, g1));
  EXPECT_FALSE(t.observe(d2, g2));
  const EpisodeMetrics m = t.finish();
  EXPECT_EQ(m.states, 3);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_EQ(m.successes, 1);
  EXPECT_DOUBLE_EQ(m.safety_rate, 1.0 - 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.reward, (10.0 * 1 - 1) / 2 - 0.01 * 3);
  EXPECT_DOUBLE_EQ(m.success_rate, 0.5);
}

TEST(Metrics, AgentsThatLeaveTheirGoalStillCountAndAllAtGoalEnds) {
  EpisodeTally t(2);
  const uint8_t none[] = {0, 0}, first[] = {1, 0}, both[] = {1, 1}, danger[] = {1, 1};
  EXPECT_FALSE(t.observe(none, first));
  EXPECT_FALSE(t.observe(danger, none));
  EXPECT_TRUE(t.observe(none, both));
  const EpisodeMetrics m = t.finish();
  EXPECT_EQ(m.successes, 2);
  EXPECT_EQ(m.collisions, 2);
  EXPECT_DOUBLE_EQ(m.safety_rate, 1.0 - 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.reward, (20.0 - 2) / 2 - 0.03);
}

TEST(Metrics, MeanAndPopulationStd) {
  const MeanStd s = mean_std({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
}

}  // namespace camx
