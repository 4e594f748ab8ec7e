#include "core/engine/task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/engine/chase_task.h"
#include "core/engine/navigation_task.h"

namespace camx {

namespace {

// three agents on a line, goals elsewhere
Episode line_episode() {
  Episode ep;
  ep.n_agents = 3;
  ep.state_dim = 2;
  ep.pos_dim = 2;
  ep.state = {0, 1, 3, 0, 0, 0};  // x row, y row
  ep.goal = {5, 5, 5, 5, 5, 5};
  return ep;
}

}  // namespace

TEST(Task, SettingsNameTheirTasks) {
  EXPECT_STREQ(task_of_setting("chase").name(), "chase");
  EXPECT_STREQ(task_of_setting("mixed").name(), "navigation");
  EXPECT_STREQ(task_of_setting("static").name(), "navigation");
  EXPECT_EQ(&task_of_setting("train"), &navigation_task());
  EXPECT_TRUE(task_of_setting("chase").goals_are_agents());
  EXPECT_FALSE(navigation_task().goals_are_agents());
}

TEST(Task, NavigationKeepsGoalsEndsWhenAllAreThereAndCountsStates) {
  Episode ep = line_episode();
  auto t = navigation_task().start(ep);
  t->place_goals(ep);
  EXPECT_EQ(ep.goal, std::vector<float>(6, 5));
  const uint8_t none[3] = {0, 0, 0}, one[3] = {1, 0, 0}, all[3] = {1, 1, 1};
  EXPECT_FALSE(t->observe(ep, 0, none, none));
  EXPECT_FALSE(t->observe(ep, 1, one, one));
  EXPECT_TRUE(t->observe(ep, 2, none, all));
  const EpisodeMetrics m = t->finish(2);
  EXPECT_EQ(m.states, 3);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_EQ(m.successes, 3);
  EXPECT_NEAR(m.safety_rate, 1.0 - 1.0 / 9, 1e-12);
  EXPECT_NEAR(m.reward, (10.0 * 3 - 1) / 3 - 0.01 * 3, 1e-12);
}

TEST(Task, ChaseSetsEachGoalToTheChasedAgentAndScoresClippedProgress) {
  Episode ep = line_episode();
  auto t = task_of_setting("chase").start(ep);
  t->place_goals(ep);
  // agent i chases agent (i - 1) mod 3: goals are x = (3, 0, 1), y = 0
  EXPECT_EQ(ep.goal, (std::vector<float>{3, 0, 1, 0, 0, 0}));
  const uint8_t none[3] = {0, 0, 0}, one[3] = {0, 1, 0};
  EXPECT_FALSE(t->observe(ep, 0, none, none));  // distances 3, 1, 2
  // agent 0 moves 1 towards its target, agent 2 moves 5 away (progress clipped at 0)
  ep.state = {1, 1, 3, 0, 0, 5};
  t->place_goals(ep);
  // distances now: agent 0 to (3, 5): sqrt(4 + 25); agent 1 to (1, 0): 0; agent 2 to (1, 0):
  // sqrt(4 + 25)
  EXPECT_FALSE(t->observe(ep, 1, one, none));  // not while some agent is away from its target
  const double d0 = std::sqrt(29.0);
  const double progress = std::clamp(3.0 - d0, 0.0, 2.0) + std::clamp(1.0 - 0.0, 0.0, 2.0) +
                          std::clamp(2.0 - d0, 0.0, 2.0);
  const EpisodeMetrics m = t->finish(1);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_NEAR(m.safety_rate, 1.0 - 1.0 / 3, 1e-12);  // over steps 1 .. T only
  EXPECT_NEAR(m.reward, progress / 3 - 1.0 / 3, 1e-6);
}

TEST(Task, ChaseEndsWhenEveryAgentIsAtItsTarget) {
  Episode ep = line_episode();
  auto t = task_of_setting("chase").start(ep);
  t->place_goals(ep);
  const uint8_t none[3] = {0, 0, 0}, two[3] = {1, 1, 0}, all[3] = {1, 1, 1};
  EXPECT_FALSE(t->observe(ep, 0, none, none));
  EXPECT_FALSE(t->observe(ep, 1, none, two));
  EXPECT_TRUE(t->observe(ep, 2, none, all));
}

TEST(Task, PerAgentRewardsAddUpToTheEpisodesReward) {
  const uint8_t none[3] = {0, 0, 0}, one[3] = {1, 0, 0}, two[3] = {0, 1, 1}, all[3] = {1, 1, 1};
  for (const char* setting : {"mixed", "chase"}) {
    Episode ep = line_episode();
    auto t = task_of_setting(setting).start(ep);
    double total = 0;
    float r[3];
    // (danger, at_goal) of four states; agent 0 reaches its goal twice (rewarded once)
    const uint8_t* flags[4][2] = {{none, none}, {one, one}, {two, none}, {none, all}};
    for (int s = 0; s < 4; ++s) {
      if (s > 0) ep.state[0] += 0.5f;  // agent 0 moves (chase: progress)
      t->place_goals(ep);
      t->observe(ep, s, flags[s][0], flags[s][1]);
      t->rewards(r);
      total += (static_cast<double>(r[0]) + r[1] + r[2]) / 3;
      if (std::string(setting) == "mixed" && s == 1) {
        EXPECT_FLOAT_EQ(r[0], 10.0f - 1.0f - 0.01f);  // reached and in danger
        EXPECT_FLOAT_EQ(r[1], -0.01f);
      }
      if (std::string(setting) == "mixed" && s == 3) {
        EXPECT_FLOAT_EQ(r[0], -0.01f);
      }
    }
    EXPECT_NEAR(total, t->finish(3).reward, 1e-5) << setting;
  }
}

}  // namespace camx
