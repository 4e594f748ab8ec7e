#include "core/nn/score_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/base/rng.h"

namespace camx {

TEST(ScoreKernel, VectorisedKernelMatchesThePlainReference) {
  Stream rng(8, 0, 0, 0, StreamPurpose::kTrain);
  for (int H : {1, 7, 64, 128}) {
    for (int n : {1, 5, 31, 32}) {
      std::vector<float> z(H), w2(H), u(static_cast<size_t>(H) * kScoreBlock);
      for (float& v : z) v = rng.uniform(-1.0f, 1.0f);
      for (float& v : w2) v = rng.uniform(-1.0f, 1.0f);
      for (float& v : u) v = rng.uniform(-1.0f, 1.0f);
      std::vector<float> fast(n), ref(n);
      score_block(z.data(), u.data(), w2.data(), 0.25f, H, n, fast.data());
      score_block_reference(z.data(), u.data(), w2.data(), 0.25f, H, n, ref.data());
      for (int j = 0; j < n; ++j) {
        // both sum over h in order with fused multiply-adds
        EXPECT_EQ(fast[j], ref[j]) << "H " << H << " n " << n << " j " << j;
        // and both are the relu-dot computed in double within float rounding
        double d = 0.25;
        for (int h = 0; h < H; ++h)
          d += w2[h] * std::max(0.0, static_cast<double>(z[h]) + u[h * kScoreBlock + j]);
        EXPECT_NEAR(fast[j], d, 1e-5);
      }
    }
  }
}

TEST(ScoreKernel, ProjectActionsIsWaTimesEachActionWithZeroPadding) {
  const int H = 3, A = 2;
  const float wa[H * A] = {1, 2, -1, 0.5f, 0, 3};
  // candidates (0.5, -1) and (1, 1), transposed
  std::vector<float> act(A * kScoreBlock, 0.0f);
  act[0] = 0.5f;
  act[kScoreBlock] = -1;
  act[1] = 1;
  act[kScoreBlock + 1] = 1;
  std::vector<float> u(H * kScoreBlock, 7.0f);
  project_actions(wa, H, A, act.data(), 2, u.data());
  EXPECT_FLOAT_EQ(u[0 * kScoreBlock + 0], 0.5f - 2);
  EXPECT_FLOAT_EQ(u[1 * kScoreBlock + 1], -1 + 0.5f);
  EXPECT_FLOAT_EQ(u[2 * kScoreBlock + 0], -3);
  EXPECT_FLOAT_EQ(u[2 * kScoreBlock + 5], 0);
}

}  // namespace camx
