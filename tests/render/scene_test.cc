#include "render/scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camx::render {

TEST(Scene, ColoursHueMixAndViridisAreTheirDefinitions) {
  const Rgba red = hue_color(0.0f, 1.0f, 1.0f), green = hue_color(1.0f / 3, 1.0f, 1.0f);
  EXPECT_FLOAT_EQ(red.r, 1);
  EXPECT_FLOAT_EQ(red.g, 0);
  EXPECT_FLOAT_EQ(green.g, 1);
  EXPECT_NEAR(green.r, 0, 1e-5);
  const Rgba wrapped = hue_color(1.0f, 1.0f, 1.0f);  // hue is periodic
  EXPECT_FLOAT_EQ(wrapped.r, red.r);
  const Rgba m = mix({0, 0, 0, 0}, {1, 0.5f, 0.25f, 1}, 0.5f);
  EXPECT_FLOAT_EQ(m.r, 0.5f);
  EXPECT_FLOAT_EQ(m.g, 0.25f);
  EXPECT_FLOAT_EQ(m.a, 0.5f);
  // viridis' first and last published stops, clamped outside [0, 1], finite for NaN
  EXPECT_NEAR(viridis(0).r, 0x44 / 255.0f, 1e-6);
  EXPECT_NEAR(viridis(1).g, 0xe7 / 255.0f, 1e-6);
  EXPECT_NEAR(viridis(2).g, viridis(1).g, 1e-6);
  EXPECT_TRUE(std::isfinite(viridis(NAN).r));
}

TEST(Scene, ShapesAddTheirVerticesToFlatBatchesInOrder) {
  Scene s(100, 80);
  s.disc(10, 10, 5, {1, 0, 0, 1});
  ASSERT_EQ(s.batches.size(), 1u);
  const Batch& b = s.batches[0];
  EXPECT_EQ(b.kind, Batch::kFlat);
  ASSERT_EQ(b.v.size() % Batch::kFlatFloats, 0u);
  const size_t n = b.v.size() / Batch::kFlatFloats;
  ASSERT_GE(n, 3u);
  // every vertex of the disc's quad lies within a pixel-and-a-bit of the disc's box and carries
  // its colour and outer radius
  for (size_t i = 0; i < n; ++i) {
    const float* v = b.v.data() + i * Batch::kFlatFloats;
    EXPECT_LE(std::abs(v[0] - 10), 7.0f);
    EXPECT_LE(std::abs(v[1] - 10), 7.0f);
    EXPECT_FLOAT_EQ(v[3], 1);
    EXPECT_FLOAT_EQ(v[4], 0);
  }
  const size_t before = s.batches[0].v.size();
  s.line(0, 0, 50, 0, 2, {0, 0, 1, 1});
  size_t total = 0;
  for (const Batch& x : s.batches) total += x.v.size();
  EXPECT_GT(total, before);
  s.text(5, 5, "hello", 12, {0, 0, 0, 1});
  ASSERT_EQ(s.texts.size(), 1u);
  EXPECT_EQ(s.texts[0].text, "hello");
}

TEST(Scene, ACameraProjectsItsTargetToTheImageCentreAndRefusesPointsBehindIt) {
  Scene s(200, 100);
  s.look_at({0, -5, 0}, {0, 0, 0}, {0, 0, 1}, 60, 0.1f, 100);
  float x = 0, y = 0, d = 0;
  ASSERT_TRUE(s.project({0, 0, 0}, x, y, d));
  EXPECT_NEAR(x, 100, 1e-3);
  EXPECT_NEAR(y, 50, 1e-3);
  EXPECT_GT(d, -1);
  EXPECT_LT(d, 1);
  // up in the world is up in the image (smaller y); right is right
  float xu = 0, yu = 0, xr = 0, yr = 0;
  ASSERT_TRUE(s.project({0, 0, 1}, xu, yu, d));
  ASSERT_TRUE(s.project({1, 0, 0}, xr, yr, d));
  EXPECT_LT(yu, y);
  EXPECT_GT(xr, x);
  EXPECT_FALSE(s.project({0, -10, 0}, x, y, d));
}

TEST(Scene, LitSolidsAreClosedSurfacesOfTheirSize) {
  Scene s(64, 64);
  s.sphere({1, 2, 3}, 0.5f, {1, 1, 1, 1}, 16);
  ASSERT_FALSE(s.batches.empty());
  const Batch& b = s.batches.back();
  EXPECT_EQ(b.kind, Batch::kLit);
  ASSERT_EQ(b.v.size() % (3 * Batch::kLitFloats), 0u);
  for (size_t i = 0; i < b.v.size(); i += Batch::kLitFloats) {
    const float dx = b.v[i] - 1, dy = b.v[i + 1] - 2, dz = b.v[i + 2] - 3;
    EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), 0.5f, 1e-4);
    // normals are unit and point outwards
    const float nx = b.v[i + 3], ny = b.v[i + 4], nz = b.v[i + 5];
    EXPECT_NEAR(nx * nx + ny * ny + nz * nz, 1.0f, 1e-4);
    EXPECT_GT(nx * dx + ny * dy + nz * dz, 0.0f);
  }
}

}  // namespace camx::render
