// Images in memory and as PNG files (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace camx::render {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // (height x width x 4), row 0 is the top row

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0) {}
  const uint8_t* at(int x, int y) const {
    return rgba.data() + (static_cast<size_t>(y) * width + x) * 4;
  }
  uint8_t* at(int x, int y) { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
};

// Writes an 8-bit RGB PNG through a temporary file and a rename (an existing file is replaced
// only by a complete one).
Status write_png(const Image& image, const std::string& path);

// Reads a PNG of any bit depth and colour type as 8-bit RGBA.
Result<Image> read_png(const std::string& path);

}  // namespace camx::render
