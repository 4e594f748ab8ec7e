#include "core/base/spatial_grid.h"

#include <gtest/gtest.h>

#include <set>

#include "core/base/rng.h"

namespace camx {

TEST(SpatialGrid, FindsExactlyThePointsABruteForceScanFinds) {
  Stream rng(2, 0, 0, 0, StreamPurpose::kScene);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + static_cast<int>(rng.below(400));
    std::vector<float> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      x[i] = rng.uniform(-5.0f, 20.0f);
      y[i] = rng.uniform(-3.0f, 12.0f);
    }
    x[0] = 200.0f;  // one point far away
    SpatialGrid grid;
    grid.build(x.data(), y.data(), n, 1.5f);
    for (int q = 0; q < 50; ++q) {
      const float px = rng.uniform(-8.0f, 25.0f), py = rng.uniform(-6.0f, 15.0f);
      std::set<int> got, want;
      grid.for_each_near(px, py, [&](int i) {
        if ((x[i] - px) * (x[i] - px) + (y[i] - py) * (y[i] - py) < 2.25f) got.insert(i);
      });
      for (int i = 0; i < n; ++i) {
        if ((x[i] - px) * (x[i] - px) + (y[i] - py) * (y[i] - py) < 2.25f) want.insert(i);
      }
      ASSERT_EQ(got, want);
    }
  }
}

}  // namespace camx
