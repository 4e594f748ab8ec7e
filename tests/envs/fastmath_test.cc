#include "envs/fastmath.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace camx {

TEST(FastMath, SinCosAgreeWithTheLibraryOverTheHeadingRange) {
  double worst = 0;
  for (int i = -200000; i <= 200000; ++i) {
    const float x = i * 6.0e-5f;  // [-12, 12]
    float s, c;
    sincos_fast(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(static_cast<double>(x))),
                      std::abs(c - std::cos(static_cast<double>(x)))});
  }
  EXPECT_LT(worst, 1e-6);
  float s, c;
  sincos_fast(1000.0f, s, c);
  EXPECT_NEAR(s, std::sin(1000.0), 1e-5);
  EXPECT_NEAR(c, std::cos(1000.0), 1e-5);
}

// the bound the dubins preference estimate relies on (envs/dubins.cc): every direction, near the
// axes and the diagonals, tiny and large magnitudes
TEST(FastMath, Atan2IsWithinOneMillionthOfTheTrueAngle) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> angle(-3.2f, 3.2f), mag(-30.0f, 8.0f);
  double worst = 0;
  auto check = [&](float y, float x) {
    const double truth = std::atan2(static_cast<double>(y), static_cast<double>(x));
    worst = std::max(worst, std::abs(atan2_fast(y, x) - truth));
  };
  for (int i = 0; i < 2000000; ++i) {
    const float r = std::exp2(mag(gen)), a = angle(gen);
    check(r * std::sin(a), r * std::cos(a));
  }
  for (int i = -100000; i <= 100000; ++i) {
    const float e = i * 1e-5f;  // around the axes and the diagonals
    for (float y : {e, 1.0f + e, -1.0f + e})
      check(y, 1.0f), check(y, -1.0f), check(1.0f, y), check(-1.0f, y);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(atan2_fast(0.0f, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(atan2_fast(0.0f, -1.0f), 3.14159265f);
  EXPECT_FLOAT_EQ(atan2_fast(-1.0f, 0.0f), -1.57079633f);
}

}  // namespace camx
