#include "render/video.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace camx::render {

namespace {

Image solid(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  Image img(w, h);
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    img.rgba[i] = r, img.rgba[i + 1] = g, img.rgba[i + 2] = b, img.rgba[i + 3] = 255;
  }
  return img;
}

}  // namespace

TEST(Video, AWrittenMp4ReadsBackWithItsFramesSizeAndCodec) {
  const std::string dir = test::temp_dir("video");
  const std::string path = dir + "/v.mp4";
  auto w = VideoWriter::open(path, 64, 48, 10);
  ASSERT_TRUE(w.ok()) << w.error().message;
  for (int k = 0; k < 25; ++k) {
    // frames 0..11 red, 12.. blue, with a white square in the top-left quarter
    Image img = k < 12 ? solid(64, 48, 220, 30, 30) : solid(64, 48, 30, 30, 220);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) img.at(x, y)[0] = img.at(x, y)[1] = img.at(x, y)[2] = 255;
    ASSERT_TRUE((*w)->add(img).ok());
  }
  EXPECT_FALSE(std::filesystem::exists(path));  // nothing at the path before close
  ASSERT_TRUE((*w)->close().ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  Image f3, f20;
  auto info = probe_video(path, 3, &f3);
  ASSERT_TRUE(info.ok()) << info.error().message;
  EXPECT_EQ(info->frames, 25);
  EXPECT_EQ(info->width, 64);
  EXPECT_EQ(info->height, 48);
  EXPECT_EQ(info->codec, "h264");
  EXPECT_EQ(info->pixel_format, "yuv420p");
  EXPECT_NEAR(info->fps, 10.0, 0.01);
  ASSERT_TRUE(probe_video(path, 20, &f20).ok());
  // colours survive the encode (within compression error), and the picture is not flipped
  EXPECT_NEAR(f3.at(48, 36)[0], 220, 12);
  EXPECT_NEAR(f3.at(48, 36)[2], 30, 12);
  EXPECT_NEAR(f20.at(48, 36)[2], 220, 12);
  EXPECT_GT(f20.at(4, 4)[1], 235);  // the white square is top left
  EXPECT_LT(f20.at(4, 44)[1], 60);  // not bottom left
  auto past = probe_video(path, 25, &f3);
  ASSERT_FALSE(past.ok());
  EXPECT_NE(past.error().message.find("has 25 frames"), std::string::npos);
}

TEST(Video, BadSizesFramesAndFilesAreRefused) {
  const std::string dir = test::temp_dir("video_bad");
  auto odd = VideoWriter::open(dir + "/o.mp4", 63, 48, 10);
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("even"), std::string::npos);
  auto nodir = VideoWriter::open(dir + "/none/x.mp4", 64, 48, 10);
  ASSERT_FALSE(nodir.ok());
  EXPECT_NE(nodir.error().message.find(dir + "/none/x.mp4"), std::string::npos);
  {
    auto w = VideoWriter::open(dir + "/a.mp4", 64, 48, 10);
    ASSERT_TRUE(w.ok());
    auto wrong = (*w)->add(solid(32, 32, 0, 0, 0));
    ASSERT_FALSE(wrong.ok());
    EXPECT_NE(wrong.error().message.find("32x32"), std::string::npos);
    // dropped without close(): no file, no temporary
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.mp4"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.mp4.tmp"));
  test::run("echo 'not a video' > " + dir + "/t.mp4");
  auto bad = probe_video(dir + "/t.mp4");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find(dir + "/t.mp4"), std::string::npos);
}

}  // namespace camx::render
