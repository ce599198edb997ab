#include "render/internal/glyph_atlas.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace turnlab::render::internal {

namespace {

// decodes one UTF-8 sequence at text[i], advancing i; malformed bytes give U+FFFD
char32_t NextCodepoint(std::string_view text, std::size_t& i) {
  const auto b0 = static_cast<unsigned char>(text[i++]);
  if (b0 < 0x80) return b0;
  int extra = b0 >= 0xF0 ? 3 : b0 >= 0xE0 ? 2 : b0 >= 0xC0 ? 1 : -1;
  if (extra < 0) return 0xFFFD;
  char32_t c = b0 & (0x3F >> extra);
  for (int k = 0; k < extra; ++k) {
    if (i >= text.size()) return 0xFFFD;
    const auto b = static_cast<unsigned char>(text[i]);
    if ((b & 0xC0) != 0x80) return 0xFFFD;
    c = (c << 6) | (b & 0x3F);
    ++i;
  }
  return c;
}

struct FtLibrary {
  FT_Library lib = nullptr;
  ~FtLibrary() {
    if (lib != nullptr) FT_Done_FreeType(lib);
  }
};
struct FtFace {
  FT_Face face = nullptr;
  ~FtFace() {
    if (face != nullptr) FT_Done_Face(face);
  }
};

}  // namespace

GlyphAtlas::GlyphAtlas(const std::string& font_path, int pixel_size) {
  if (pixel_size < 4 || pixel_size > 400) {
    throw std::runtime_error("font size must be in [4, 400] px, got " + std::to_string(pixel_size));
  }
  FtLibrary ft;
  if (FT_Init_FreeType(&ft.lib) != 0) throw std::runtime_error("FreeType initialisation failed");
  FtFace face;
  if (FT_New_Face(ft.lib, font_path.c_str(), 0, &face.face) != 0) {
    throw std::runtime_error("cannot load font " + font_path +
                             " (install fonts-dejavu-core or set font_path)");
  }
  if (FT_Set_Pixel_Sizes(face.face, 0, static_cast<FT_UInt>(pixel_size)) != 0) {
    throw std::runtime_error("font " + font_path + " cannot be scaled to " +
                             std::to_string(pixel_size) + " px");
  }
  ascender_ = static_cast<int>(std::lround(face.face->size->metrics.ascender / 64.0));
  line_height_ = static_cast<int>(std::lround(face.face->size->metrics.height / 64.0));

  std::vector<char32_t> codepoints;
  for (char32_t c = 32; c < 127; ++c) codepoints.push_back(c);
  for (char32_t c : {U'°', U'²', U'Δ', U'τ', U'−', U'·', U'≤', U'≥', U'→', U'±'}) {
    codepoints.push_back(c);
  }

  // rasterise every glyph, then pack them in rows (shelf packing) with a 1 px border
  struct Raster {
    char32_t c;
    Glyph g;
    std::vector<std::uint8_t> bitmap;
  };
  std::vector<Raster> rasters;
  for (char32_t c : codepoints) {
    const FT_UInt index = FT_Get_Char_Index(face.face, c);
    if (index == 0 && c != U' ') continue;
    if (FT_Load_Glyph(face.face, index, FT_LOAD_RENDER | FT_LOAD_TARGET_NORMAL) != 0) continue;
    const FT_GlyphSlot slot = face.face->glyph;
    Raster r{c, {}, {}};
    r.g.left = slot->bitmap_left;
    r.g.top = slot->bitmap_top;
    r.g.w = static_cast<int>(slot->bitmap.width);
    r.g.h = static_cast<int>(slot->bitmap.rows);
    r.g.advance = static_cast<float>(std::lround(slot->advance.x / 64.0));
    r.bitmap.resize(static_cast<std::size_t>(r.g.w) * r.g.h);
    for (int y = 0; y < r.g.h; ++y) {
      const unsigned char* row = slot->bitmap.buffer + y * slot->bitmap.pitch;
      std::copy(row, row + r.g.w, r.bitmap.begin() + static_cast<std::ptrdiff_t>(y) * r.g.w);
    }
    rasters.push_back(std::move(r));
  }
  width_ = 512;
  int x = 4, y = 0, row_h = 4;  // the first 4x4 block is the solid texel area
  for (Raster& r : rasters) {
    if (x + r.g.w + 1 > width_) {
      x = 0;
      y += row_h + 1;
      row_h = 0;
    }
    r.g.atlas_x = x;
    r.g.atlas_y = y;
    x += r.g.w + 1;
    row_h = std::max(row_h, r.g.h);
  }
  height_ = 1;
  while (height_ < y + row_h + 1) height_ *= 2;
  pixels_.assign(static_cast<std::size_t>(width_) * height_, 0);
  for (int yy = 0; yy < 3; ++yy) {
    for (int xx = 0; xx < 3; ++xx) pixels_[yy * width_ + xx] = 255;
  }
  solid_u_ = 1.5f / width_;
  solid_v_ = 1.5f / height_;
  for (const Raster& r : rasters) {
    for (int yy = 0; yy < r.g.h; ++yy) {
      std::copy(
          r.bitmap.begin() + static_cast<std::ptrdiff_t>(yy) * r.g.w,
          r.bitmap.begin() + static_cast<std::ptrdiff_t>(yy + 1) * r.g.w,
          pixels_.begin() + static_cast<std::ptrdiff_t>(r.g.atlas_y + yy) * width_ + r.g.atlas_x);
    }
    glyphs_[r.c] = r.g;
  }
  if (glyphs_.find(U'?') == glyphs_.end()) {
    throw std::runtime_error("font " + font_path + " has no '?' glyph");
  }
}

const GlyphAtlas::Glyph& GlyphAtlas::Find(char32_t c) const {
  const auto it = glyphs_.find(c);
  return it != glyphs_.end() ? it->second : glyphs_.at(U'?');
}

float GlyphAtlas::Layout(std::string_view text, float x, float y,
                         std::vector<GlyphQuad>* out) const {
  const float x_start = std::round(x);
  const float baseline = std::round(y);
  float pen = x_start;
  for (std::size_t i = 0; i < text.size();) {
    const Glyph& g = Find(NextCodepoint(text, i));
    if (out != nullptr && g.w > 0 && g.h > 0) {
      const float x0 = pen + static_cast<float>(g.left);
      const float y0 = baseline - static_cast<float>(g.top);
      out->push_back({x0, y0, x0 + g.w, y0 + g.h, static_cast<float>(g.atlas_x) / width_,
                      static_cast<float>(g.atlas_y) / height_,
                      static_cast<float>(g.atlas_x + g.w) / width_,
                      static_cast<float>(g.atlas_y + g.h) / height_});
    }
    pen += g.advance;
  }
  return pen - x_start;
}

}  // namespace turnlab::render::internal
