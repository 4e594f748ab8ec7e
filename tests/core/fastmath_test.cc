#include "core/fastmath.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace camx
