#include "envs/single_worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "envs/dubins.h"

namespace camx {

TEST(SingleWorlds, RectangleDistanceStepsAndDanger) {
  Rect r{0, 0, 1, 0.5f};
  EXPECT_FLOAT_EQ(rect_distance(r, 0, 0), -0.5f);
  EXPECT_FLOAT_EQ(rect_distance(r, 2, 0), 1.0f);
  EXPECT_NEAR(rect_distance(r, 4, 4.5f), 5.0f, 1e-6);
  const SingleWorld* p = &point_world();
  EXPECT_EQ(p->name, "point");
  float x[2] = {0, -1.7f}, a[2] = {2.0f, -0.5f}, n[2];
  p->step(x, a, n);
  EXPECT_FLOAT_EQ(n[0], 0.05f);  // the action is clipped to [-1, 1]
  EXPECT_FLOAT_EQ(n[1], -1.725f);
  EXPECT_NEAR(p->preference(x, a, p->goal), 0.05f * 0.05f + 3.425f * 3.425f, 1e-4);
  EXPECT_EQ(p->rects.size(), 3u);
  for (const Rect& q : p->rects) {
    const float inside[2] = {q.cx, q.cy}, near[2] = {q.cx + q.hx + 0.04f, q.cy},
                clear[2] = {q.cx + q.hx + 0.06f, q.cy};
    EXPECT_TRUE(p->danger(inside));
    EXPECT_TRUE(p->danger(near));
    EXPECT_FALSE(p->danger(clear));
  }
  const float start[2] = {0, -1.7f};
  EXPECT_FALSE(p->danger(start));
  EXPECT_FALSE(p->danger(p->goal));
  Stream rng(0, 0, 0, 0, StreamPurpose::kScene);
  for (int k = 0; k < 200; ++k) {
    float q[2];
    p->free_point(rng, q);
    EXPECT_FALSE(p->danger(q));
    EXPECT_TRUE(q[0] >= -2 && q[0] <= 2 && q[1] >= -2 && q[1] <= 2);
  }
}

TEST(SingleWorlds, DubinsSingleMovesLikeTheSwarmDubins) {
  const SingleWorld* w = &dubins_single_world();
  EXPECT_EQ(w->name, "dubins-single");
  DubinsEnv env;
  Episode ep = DubinsEnv::make_episode({0.1f}, {-1.0f}, {0.4f}, {1.2f}, {}, {}, 4, 1.5f);
  const float a[2] = {0.7f, -0.3f};
  float x[4] = {0.1f, -1.0f, 0.4f, 1.2f}, n[4];
  w->step(x, a, n);
  env.step(ep, a);
  for (int v = 0; v < 4; ++v) EXPECT_NEAR(n[v], ep.var(v)[0], 1e-6) << v;
  float f[5];
  w->features(x, f);
  EXPECT_FLOAT_EQ(f[3], std::sin(1.2f));
  EXPECT_FLOAT_EQ(f[4], std::cos(1.2f));
  Stream rng(3, 0, 0, 0, StreamPurpose::kScene);
  for (int k = 0; k < 50; ++k) {
    float s[4];
    w->evaluation_start(rng, s);
    EXPECT_TRUE(s[0] >= -0.3f && s[0] <= 0.3f);
    EXPECT_EQ(s[1], -1.7f);
    EXPECT_EQ(s[2], 0.0f);
    EXPECT_FLOAT_EQ(s[3], std::numbers::pi_v<float> / 2);
  }
}

TEST(SingleWorlds, RectanglesAreDangerInsideAndTrainingStatesAreFree) {
  for (const SingleWorld* w : {&point_world(), &dubins_single_world()}) {
    for (const Rect& r : w->rects) {
      float centre[4] = {r.cx, r.cy, 0, 0};
      EXPECT_TRUE(w->danger(centre)) << w->name;
      EXPECT_LT(rect_distance(r, r.cx, r.cy), 0);
      EXPECT_NEAR(rect_distance(r, r.cx + r.hx + 0.5f, r.cy), 0.5f, 1e-5);
    }
    Stream rng(3, 0, 0, 0, StreamPurpose::kScene);
    for (int k = 0; k < 200; ++k) {
      float s[4];
      w->training_state(rng, s);
      EXPECT_FALSE(w->danger(s));
      EXPECT_GE(s[0], w->lo);
      EXPECT_LE(s[0], w->hi);
    }
  }
}

}  // namespace camx
