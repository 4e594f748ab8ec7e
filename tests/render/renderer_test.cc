#include "render/renderer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace camx::render {

namespace {

std::unique_ptr<Renderer> make(int w, int h, int samples) {
  auto r = Renderer::create(w, h, samples);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? std::move(*r) : nullptr;
}

bool near(const uint8_t* p, Rgba c, int tol = 3) {
  return std::abs(p[0] - static_cast<int>(std::lround(c.r * 255))) <= tol &&
         std::abs(p[1] - static_cast<int>(std::lround(c.g * 255))) <= tol &&
         std::abs(p[2] - static_cast<int>(std::lround(c.b * 255))) <= tol;
}

}  // namespace

TEST(Renderer, ADiscHasItsColourInsideAndTheBackgroundOutside) {
  for (int samples : {0, 4}) {
    auto r = make(96, 64, samples);
    ASSERT_TRUE(r);
    Scene s(96, 64);
    s.background = {1, 1, 1, 1};
    const Rgba agent = hue_color(0.3f);
    s.disc(20.0f, 16.0f, 8.5f, agent);  // top left: row 0 of the image is the top
    Image img;
    r->render(s, img);
    ASSERT_EQ(img.width, 96);
    ASSERT_EQ(img.height, 64);
    EXPECT_TRUE(near(img.at(20, 16), agent)) << "samples " << samples;
    EXPECT_TRUE(near(img.at(25, 16), agent));         // 5 px from the centre, inside
    EXPECT_TRUE(near(img.at(20, 26), {1, 1, 1, 1}));  // 10 px below, outside
    EXPECT_TRUE(near(img.at(80, 50), {1, 1, 1, 1}));
    EXPECT_TRUE(near(img.at(20, 48), {1, 1, 1, 1}));  // the mirror image is empty
    // the edge is anti-aliased: a pixel on the circle (its centre 28.5 is 8.5 away) is a blend
    const uint8_t* edge = img.at(28, 16);
    EXPECT_FALSE(near(edge, agent, 10));
    EXPECT_FALSE(near(edge, {1, 1, 1, 1}, 10));
    for (int y = 0; y < 64; ++y) EXPECT_EQ(img.at(0, y)[3], 255);  // opaque
  }
}

TEST(Renderer, RingsLinesAndTextCoverWhereTheyAreDrawn) {
  auto r = make(160, 80, 0);
  ASSERT_TRUE(r);
  Scene s(160, 80);
  const Rgba red{1, 0, 0, 1}, blue{0, 0, 1, 1}, black{0, 0, 0, 1};
  s.ring(30, 30, 10, 14, red);
  s.line(60, 10, 150, 10, 4, blue);
  s.text(60, 60, "camx", 24, black, HAlign::kLeft, VAlign::kBaseline);
  Image img;
  r->render(s, img);
  EXPECT_TRUE(near(img.at(42, 30), red));           // on the ring
  EXPECT_TRUE(near(img.at(30, 30), {1, 1, 1, 1}));  // its hole
  EXPECT_TRUE(near(img.at(100, 10), blue));
  EXPECT_TRUE(near(img.at(100, 16), {1, 1, 1, 1}));
  // the text darkens pixels in its box above the baseline and none far from it
  int dark_in = 0, dark_out = 0;
  const float w = r->text_width("camx", 24);
  EXPECT_GT(w, 40.0f);
  EXPECT_LT(w, 80.0f);
  for (int y = 40; y < 62; ++y)
    for (int x = 60; x < 60 + static_cast<int>(w); ++x) dark_in += img.at(x, y)[0] < 128;
  for (int y = 40; y < 62; ++y)
    for (int x = 130; x < 160; ++x) dark_out += img.at(x, y)[0] < 128;
  EXPECT_GT(dark_in, 60);
  EXPECT_EQ(dark_out, 0);
}

TEST(Renderer, ALitMeshCoversTheProjectedBoundingBoxOfItsVertices) {
  auto r = make(128, 96, 4);
  ASSERT_TRUE(r);
  Scene s(128, 96);
  s.look_at({2.0f, -2.5f, 1.8f}, {0, 0, 0}, {0, 0, 1}, 40.0f, 0.1f, 20.0f);
  // a box mesh (8 vertices, 12 triangles) under a rotation and offset
  const float v[] = {-0.4f, -0.3f, -0.2f, 0.4f, -0.3f, -0.2f, 0.4f, 0.3f, -0.2f, -0.4f, 0.3f, -0.2f,
                     -0.4f, -0.3f, 0.5f,  0.4f, -0.3f, 0.5f,  0.4f, 0.3f, 0.5f,  -0.4f, 0.3f, 0.5f};
  std::vector<float> n(v, v + 24);
  const uint32_t t[] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                        1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<3, 3>(0, 0) = Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  m(0, 3) = 0.1f;
  s.mesh(v, n.data(), 8, t, 12, m, {0.8f, 0.4f, 0.1f, 1});
  Image img;
  r->render(s, img);
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f p =
        m.block<3, 3>(0, 0) * Eigen::Map<const Eigen::Vector3f>(v + 3 * k) + m.block<3, 1>(0, 3);
    float x, y, d;
    ASSERT_TRUE(s.project(p, x, y, d));
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  int cx0 = 1 << 20, cx1 = -1, cy0 = 1 << 20, cy1 = -1;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y)[2] < 200) {  // not white
        cx0 = std::min(cx0, x), cx1 = std::max(cx1, x), cy0 = std::min(cy0, y),
        cy1 = std::max(cy1, y);
      }
  EXPECT_NEAR(cx0, x0, 1.5);
  EXPECT_NEAR(cx1 + 1, x1, 1.5);
  EXPECT_NEAR(cy0, y0, 1.5);
  EXPECT_NEAR(cy1 + 1, y1, 1.5);
  // and the centre of the box is covered
  EXPECT_LT(img.at(static_cast<int>((x0 + x1) / 2), static_cast<int>((y0 + y1) / 2))[2], 200);
}

TEST(Renderer, APersistentMeshInstanceDrawsLikeTheSameMeshExpanded) {
  auto r = make(128, 96, 4);
  ASSERT_TRUE(r);
  const float v[] = {-0.4f, -0.3f, -0.2f, 0.4f, -0.3f, -0.2f, 0.4f, 0.3f, -0.2f, -0.4f, 0.3f, -0.2f,
                     -0.4f, -0.3f, 0.5f,  0.4f, -0.3f, 0.5f,  0.4f, 0.3f, 0.5f,  -0.4f, 0.3f, 0.5f};
  const std::vector<float> n(v, v + 24);
  const uint32_t t[] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                        1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  Image expanded, instanced;
  for (int frame = 0; frame < 3; ++frame) {  // the GPU copy is made once and reused
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<3, 3>(0, 0) =
        Eigen::AngleAxisf(0.5f + 0.3f * frame, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    m(0, 3) = 0.1f * frame;
    Scene a(128, 96), b(128, 96);
    for (Scene* s : {&a, &b})
      s->look_at({2.0f, -2.5f, 1.8f}, {0, 0, 0}, {0, 0, 1}, 40.0f, 0.1f, 20.0f);
    a.mesh(v, n.data(), 8, t, 12, m, {0.8f, 0.4f, 0.1f, 1});
    b.mesh_instance({v, v, n.data(), 8, t, 12}, m, {0.8f, 0.4f, 0.1f, 1});
    r->render(a, expanded);
    r->render(b, instanced);
    int differ = 0, covered = 0;
    for (int y = 0; y < 96; ++y)
      for (int x = 0; x < 128; ++x) {
        const uint8_t *p = expanded.at(x, y), *q = instanced.at(x, y);
        covered += p[2] < 200;
        for (int c = 0; c < 3; ++c) differ += std::abs(p[c] - q[c]) > 2;
      }
    EXPECT_GT(covered, 500) << frame;
    EXPECT_EQ(differ, 0) << frame;
  }
}

TEST(Renderer, EveryFrameStartsWithAClearDepthBufferAfterTranslucentBatches) {
  for (int samples : {0, 4}) {
    auto r = make(64, 64, samples);
    ASSERT_TRUE(r);
    Image img;
    // frame 1: a near opaque box, then a translucent sphere (it leaves depth writes off)
    Scene a(64, 64);
    a.look_at({0, -3, 0}, {0, 0, 0}, {0, 0, 1}, 40.0f, 0.1f, 20.0f);
    a.box({0, -1, 0}, {0.5f, 0.1f, 0.5f}, Eigen::Matrix3f::Identity(), {0, 0, 1, 1});
    a.sphere({0.8f, 0, 0.8f}, 0.1f, {0, 1, 0, 0.5f});
    r->render(a, img);
    EXPECT_GT(img.at(32, 32)[2], 60) << samples;  // the blue box (dimly lit from behind)
    EXPECT_LT(img.at(32, 32)[0], 30) << samples;
    // frame 2: only a box behind where the first one was; it must show
    Scene b(64, 64);
    b.look_at({0, -3, 0}, {0, 0, 0}, {0, 0, 1}, 40.0f, 0.1f, 20.0f);
    b.box({0, 1, 0}, {0.5f, 0.1f, 0.5f}, Eigen::Matrix3f::Identity(), {1, 0, 0, 1});
    r->render(b, img);
    const uint8_t* p = img.at(32, 32);
    EXPECT_GT(p[0], 80) << samples;
    EXPECT_LT(p[1], 40) << samples;
    EXPECT_LT(p[2], 40) << samples;  // red, not the white background
  }
}

TEST(Renderer, RefusesSizesOutOfRangeAndAMissingFont) {
  auto r = Renderer::create(8, 8);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("out of range"), std::string::npos);
  r = Renderer::create(64, 64, 0, "/nonexistent/font.ttf");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/nonexistent/font.ttf not found"), std::string::npos);
}

}  // namespace camx::render
