#include "core/base/phase_clock.h"

#include <gtest/gtest.h>

#include <thread>

namespace camx {
namespace {

TEST(PhaseClock, AddsEachPhaseInTheOrderOfItsFirstUse) {
  PhaseClock c;
  c.add("rollout", 1.5);
  c.add("forward", 0.25);
  c.add("rollout", 0.5);
  ASSERT_EQ(c.phases().size(), 2u);
  EXPECT_EQ(c.phases()[0].first, "rollout");
  EXPECT_DOUBLE_EQ(c.seconds("rollout"), 2.0);
  EXPECT_DOUBLE_EQ(c.seconds("forward"), 0.25);
  EXPECT_DOUBLE_EQ(c.seconds("validation"), 0.0);
  EXPECT_DOUBLE_EQ(c.total(), 2.25);
  PhaseClock d;
  d.add("forward", 1.0);
  d.add("optimiser", 1.0);
  c.add(d.phases());
  EXPECT_DOUBLE_EQ(c.seconds("forward"), 1.25);
  EXPECT_EQ(c.phases().back().first, "optimiser");
}

TEST(PhaseClock, TimesWhatItRunsAndPassesItsValueOn) {
  PhaseClock c;
  const int v = c.time("sleep", [] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return 7;
  });
  EXPECT_EQ(v, 7);
  EXPECT_GE(c.seconds("sleep"), 0.019);
  // a phase that throws is still timed
  EXPECT_THROW(c.time("throws", []() -> int { throw 1; }), int);
  EXPECT_EQ(c.phases().size(), 2u);
  c.add_flops(3e9);
  EXPECT_DOUBLE_EQ(c.flops(), 3e9);
}

}  // namespace
}  // namespace camx
