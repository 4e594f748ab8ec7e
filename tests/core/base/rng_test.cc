#include "core/base/rng.h"

#include <gtest/gtest.h>

namespace camx {

TEST(Rng, SameKeySameSequence) {
  Stream a(7, 3, 11, 42, StreamPurpose::kCandidates), b(7, 3, 11, 42, StreamPurpose::kCandidates);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next());
}

TEST(Rng, EveryKeyFieldChangesTheStream) {
  const uint64_t base = Stream(1, 2, 3, 4, StreamPurpose::kScene).next();
  EXPECT_NE(base, Stream(9, 2, 3, 4, StreamPurpose::kScene).next());
  EXPECT_NE(base, Stream(1, 9, 3, 4, StreamPurpose::kScene).next());
  EXPECT_NE(base, Stream(1, 2, 9, 4, StreamPurpose::kScene).next());
  EXPECT_NE(base, Stream(1, 2, 3, 9, StreamPurpose::kScene).next());
  EXPECT_NE(base, Stream(1, 2, 3, 4, StreamPurpose::kDecompose).next());
}

TEST(Rng, UniformAndBelowStayInRangeWithTheRightMean) {
  Stream s(5, 0, 0, 0, StreamPurpose::kScene);
  double sum = 0;
  int counts[7] = {};
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const float u = s.uniform();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    sum += u;
    const uint32_t k = s.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  for (int c : counts) EXPECT_NEAR(c / static_cast<double>(n), 1.0 / 7, 0.005);
}

}  // namespace camx
