#include "render/font.h"

#include <gtest/gtest.h>

namespace camx::render {

TEST(Font, DecodesUtf8AndMeasuresText) {
  EXPECT_EQ(decode_utf8("a\xcf\x86\xc2\xb7"), (std::vector<uint32_t>{'a', 0x3c6, 0xb7}));
  EXPECT_EQ(decode_utf8("\xff"
                        "b"),
            (std::vector<uint32_t>{'?', 'b'}));
  EXPECT_EQ(decode_utf8("\xcf"), (std::vector<uint32_t>{'?'}));  // cut short
  auto f = Font::open();
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_GT((*f)->measure("ab", 16), (*f)->measure("a", 16));
  EXPECT_GT((*f)->measure("a", 32), 1.5f * (*f)->measure("a", 16));
  const GlyphAtlas& a = (*f)->atlas(16);
  EXPECT_NE(a.find(0x3c6), a.find('?'));  // phi has its own glyph
}

TEST(Font, AnAtlasHoldsEveryPrintableAsciiGlyphInsideItsBounds) {
  auto f = Font::open();
  ASSERT_TRUE(f.ok()) << f.error().message;
  const GlyphAtlas& a = (*f)->atlas(20);
  EXPECT_EQ(a.px, 20);
  EXPECT_EQ(a.coverage.size(), static_cast<size_t>(a.width) * a.height);
  EXPECT_GT(a.ascent, 0);
  EXPECT_GT(a.descent, 0);
  for (uint32_t c = 33; c < 127; ++c) {
    const Glyph* g = a.find(c);
    ASSERT_NE(g, nullptr) << c;
    EXPECT_GE(g->x, 0);
    EXPECT_GE(g->y, 0);
    EXPECT_LE(g->x + g->w, a.width) << c;
    EXPECT_LE(g->y + g->h, a.height) << c;
    EXPECT_GT(g->advance, 0) << c;
  }
  // a glyph's bitmap holds ink: 'M' covers some pixels fully
  const Glyph* m = a.find('M');
  int full = 0;
  for (int y = 0; y < m->h; ++y)
    for (int x = 0; x < m->w; ++x)
      full += a.coverage[static_cast<size_t>(m->y + y) * a.width + m->x + x] > 200;
  EXPECT_GT(full, 10);
  // the same size twice is the same atlas
  EXPECT_EQ(&(*f)->atlas(20), &a);
}

TEST(Font, AMissingFileIsRefusedNamingIt) {
  auto f = Font::open("/nonexistent/font.ttf");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("/nonexistent/font.ttf"), std::string::npos);
}

}  // namespace camx::render
