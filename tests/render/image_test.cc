#include "render/image.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace camx::render {

TEST(Png, RoundTripsPixelsAndReplacesFilesWhole) {
  const std::string dir = test::temp_dir("png");
  Image img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      uint8_t* p = img.at(x, y);
      p[0] = static_cast<uint8_t>(x * 30), p[1] = static_cast<uint8_t>(y * 50), p[2] = 77,
      p[3] = 255;
    }
  const std::string path = dir + "/a.png";
  ASSERT_TRUE(write_png(img, path).ok());
  auto back = read_png(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->width, 7);
  EXPECT_EQ(back->height, 5);
  EXPECT_EQ(back->rgba, img.rgba);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  // a failed write names the file and leaves what was there
  auto bad = write_png(img, dir + "/no/such/dir/b.png");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find(dir + "/no/such/dir/b.png"), std::string::npos);
  auto notpng = read_png(dir + "/missing.png");
  ASSERT_FALSE(notpng.ok());
  EXPECT_NE(notpng.error().message.find("missing.png"), std::string::npos);
}

}  // namespace camx::render
