// Text rasterised with FreeType from a TrueType font (DejaVu Sans from Debian's
// fonts-dejavu-core by default) into one glyph atlas per pixel size.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace camx::render {

inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct Glyph {
  int x = 0, y = 0, w = 0, h = 0;  // its rectangle in the atlas
  int left = 0, top = 0;           // bitmap offset from the pen position (top is up)
  float advance = 0;               // pen advance (pixels)
};

// The glyphs of one pixel size: printable ASCII and the few symbols camx's labels use.
struct GlyphAtlas {
  int px = 0;
  int width = 0, height = 0;
  std::vector<uint8_t> coverage;  // (height x width) 8-bit coverage
  float ascent = 0, descent = 0;  // pixels above and below the baseline (descent > 0)
  std::map<uint32_t, Glyph> glyphs;
  const Glyph* find(uint32_t codepoint) const;
};

class Font {
 public:
  // Opens a TrueType/OpenType file; the error names the file.
  static Result<std::unique_ptr<Font>> open(const std::string& path = kDefaultFont);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  // the atlas of a pixel size (built on first use)
  const GlyphAtlas& atlas(int px);
  // width in pixels of a UTF-8 string at a pixel size
  float measure(const std::string& text, int px);

 private:
  Font() = default;
  struct Face;
  std::unique_ptr<Face> face_;
  std::map<int, GlyphAtlas> atlases_;
};

// UTF-8 => code points (invalid bytes become '?')
std::vector<uint32_t> decode_utf8(const std::string& s);

}  // namespace camx::render
