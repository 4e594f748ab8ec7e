#include "render/font.h"

#include <ft2build.h>

#include "core/io/input_file.h"
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace camx::render {

struct Font::Face {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  ~Face() {
    if (face) FT_Done_Face(face);
    if (lib) FT_Done_FreeType(lib);
  }
};

const Glyph* GlyphAtlas::find(uint32_t cp) const {
  auto it = glyphs.find(cp);
  if (it != glyphs.end()) return &it->second;
  it = glyphs.find('?');
  return it == glyphs.end() ? nullptr : &it->second;
}

std::vector<uint32_t> decode_utf8(const std::string& s) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<uint8_t>(s[i]);
    int extra = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : -1;
    if (extra < 0 || (extra > 0 && i + extra >= s.size())) {
      out.push_back('?');
      ++i;
      continue;
    }
    uint32_t cp = extra == 0 ? b : (b & (0x3f >> extra));
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto c = static_cast<uint8_t>(s[i + k]);
      if ((c >> 6) != 2) ok = false;
      cp = (cp << 6) | (c & 0x3f);
    }
    out.push_back(ok ? cp : '?');
    i += ok ? extra + 1 : 1;
  }
  return out;
}

Result<std::unique_ptr<Font>> Font::open(const std::string& path) {
  if (!path_exists(path))
    return Error{"font " + path + " not found (install Debian's fonts-dejavu-core; " +
                 "scripts/setup.sh does)"};
  std::unique_ptr<Font> f(new Font());
  f->face_ = std::make_unique<Face>();
  if (FT_Init_FreeType(&f->face_->lib) != 0) return Error{"FreeType could not start"};
  if (FT_New_Face(f->face_->lib, path.c_str(), 0, &f->face_->face) != 0)
    return Error{"font " + path + " is not a TrueType/OpenType font FreeType can read"};
  return f;
}

Font::~Font() = default;

const GlyphAtlas& Font::atlas(int px) {
  px = std::clamp(px, 4, 256);
  auto it = atlases_.find(px);
  if (it != atlases_.end()) return it->second;
  GlyphAtlas& a = atlases_[px];
  a.px = px;
  FT_Face face = face_->face;
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
  a.ascent = static_cast<float>(face->size->metrics.ascender) / 64.0f;
  a.descent = -static_cast<float>(face->size->metrics.descender) / 64.0f;

  std::vector<uint32_t> cps;
  for (uint32_t c = 32; c < 127; ++c) cps.push_back(c);
  // degree, plus-minus, multiplication, Greek letters of the labels, minus, en dash, middle dot
  for (uint32_t c : {0xb0u, 0xb1u, 0xd7u, 0x3b8u, 0x3c6u, 0x3c9u, 0x394u, 0x2212u, 0x2013u, 0xb7u})
    cps.push_back(c);

  // shelf packing into an atlas 1024 pixels wide
  a.width = 1024;
  int x = 1, y = 1, shelf = 0;
  struct Bitmap {
    uint32_t cp;
    Glyph g;
    std::vector<uint8_t> pixels;
  };
  std::vector<Bitmap> bitmaps;
  for (uint32_t cp : cps) {
    if (FT_Load_Char(face, cp, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) continue;
    const FT_Bitmap& bm = face->glyph->bitmap;
    Bitmap b;
    b.cp = cp;
    b.g.w = static_cast<int>(bm.width);
    b.g.h = static_cast<int>(bm.rows);
    b.g.left = face->glyph->bitmap_left;
    b.g.top = face->glyph->bitmap_top;
    b.g.advance = static_cast<float>(face->glyph->advance.x) / 64.0f;
    b.pixels.resize(static_cast<size_t>(b.g.w) * b.g.h);
    for (int r = 0; r < b.g.h; ++r)
      std::copy_n(bm.buffer + static_cast<ptrdiff_t>(r) * bm.pitch, b.g.w,
                  b.pixels.begin() + static_cast<ptrdiff_t>(r) * b.g.w);
    if (x + b.g.w + 1 > a.width) {
      x = 1;
      y += shelf + 1;
      shelf = 0;
    }
    b.g.x = x;
    b.g.y = y;
    x += b.g.w + 1;
    shelf = std::max(shelf, b.g.h);
    bitmaps.push_back(std::move(b));
  }
  a.height = y + shelf + 1;
  a.coverage.assign(static_cast<size_t>(a.width) * a.height, 0);
  for (const Bitmap& b : bitmaps) {
    for (int r = 0; r < b.g.h; ++r)
      std::copy_n(b.pixels.begin() + static_cast<ptrdiff_t>(r) * b.g.w, b.g.w,
                  a.coverage.begin() + static_cast<ptrdiff_t>(b.g.y + r) * a.width + b.g.x);
    a.glyphs[b.cp] = b.g;
  }
  return a;
}

float Font::measure(const std::string& text, int px) {
  const GlyphAtlas& a = atlas(px);
  float w = 0;
  for (uint32_t cp : decode_utf8(text))
    if (const Glyph* g = a.find(cp)) w += g->advance;
  return w;
}

}  // namespace camx::render
