#include "core/baselines/ddpg.h"

#include <gtest/gtest.h>

#include "envs/car.h"
#include "envs/registry.h"

namespace camx {

// contacts split check's danger by kind; the reward adds the reference's terms
TEST(Ddpg, ContactsSplitTheDangerAndTheRewardAddsItsTerms) {
  CarEnv car;
  // agent 0 within 0.3 of agent 1; agent 2 within 0.3 of the obstacle; agent 3 clear
  Episode ep = CarEnv::make_episode({1.0f, 1.2f, 3.0f, 3.0f}, {1.0f, 1.0f, 1.0f, 3.0f},
                                    {0.0f, 0.0f, 0.0f, 0.0f}, {3.2f}, {1.0f}, 4, 1.5f);
  EnvScratch s;
  std::vector<uint8_t> with_agent(4), with_obstacle(4), danger(4), at_goal(4);
  ASSERT_TRUE(car.contacts(ep, with_agent.data(), with_obstacle.data(), s));
  EXPECT_EQ(with_agent, (std::vector<uint8_t>{1, 1, 0, 0}));
  EXPECT_EQ(with_obstacle, (std::vector<uint8_t>{0, 0, 1, 0}));
  car.check(ep, danger.data(), at_goal.data(), s);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(danger[i], with_agent[i] | with_obstacle[i]);
  // the drone measures agents in 3-D: the same pair 0.5 apart in height is clear
  const Env& drone = *find_env("drone");
  auto params = drone.setting_params("mixed", 2, -1);
  auto dep = drone.make_scene(*params, 0);
  ASSERT_TRUE(dep.ok());
  dep->var(0)[0] = dep->var(0)[1] = 5.0f;
  dep->var(1)[0] = dep->var(1)[1] = 5.0f;
  dep->var(2)[0] = 1.0f;
  dep->var(2)[1] = 1.5f;
  std::vector<uint8_t> wa(2), wo(2);
  ASSERT_TRUE(drone.contacts(*dep, wa.data(), wo.data(), s));
  EXPECT_EQ(wa, (std::vector<uint8_t>{0, 0}));
  dep->var(2)[1] = 1.2f;
  drone.contacts(*dep, wa.data(), wo.data(), s);
  EXPECT_EQ(wa, (std::vector<uint8_t>{1, 1}));
  // the ur5 does not split its contacts
  Episode none;
  EXPECT_FALSE(find_env("ur5")->contacts(none, wa.data(), wo.data(), s));

  std::vector<float> before, after;
  ep.goal = {2.0f, 2.0f, 2.0f, 2.0f, 1.0f, 1.0f, 1.0f, 1.0f};
  goal_distances(car.spec(), ep, before);
  EXPECT_FLOAT_EQ(before[0], 1.0f);
  EXPECT_FLOAT_EQ(before[3], std::sqrt(1.0f + 4.0f));
  after = before;
  after[0] -= 0.05f;  // 0.05 closer
  after[1] += 0.05f;  // 0.05 farther
  std::vector<float> r(4);
  ddpg_rewards(4, with_agent.data(), with_obstacle.data(), before.data(), after.data(), false,
               r.data());
  EXPECT_NEAR(r[0], -0.1f + 0.5f - 10.0f, 1e-5f);
  EXPECT_NEAR(r[1], -0.1f - 0.5f - 10.0f, 1e-5f);
  EXPECT_NEAR(r[2], -0.1f - 10.0f, 1e-5f);
  EXPECT_NEAR(r[3], -0.1f, 1e-5f);
  ddpg_rewards(4, with_agent.data(), with_obstacle.data(), before.data(), before.data(), true,
               r.data());
  EXPECT_NEAR(r[3], 9.9f, 1e-5f);
}

}  // namespace camx
