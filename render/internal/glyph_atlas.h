// Internal to render/: a glyph atlas rasterised once with FreeType (8-bit anti-aliased
// coverage) and a simple left-to-right text layout over it. No FreeType type leaks out.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace turnlab::render::internal {

/// A textured screen-space rectangle: pixel coordinates (x right, y down) and atlas texture
/// coordinates in [0, 1].
struct GlyphQuad {
  float x0, y0, x1, y1;
  float u0, v0, u1, v1;
};

class GlyphAtlas {
 public:
  /// Rasterises printable ASCII and a few symbols (° ² Δ τ − · ≤ ≥ →) of the TrueType font at
  /// `font_path` at `pixel_size` [px]. Throws std::runtime_error naming the path on failure.
  GlyphAtlas(const std::string& font_path, int pixel_size);

  int width() const { return width_; }
  int height() const { return height_; }
  /// width() * height() coverage bytes, row 0 = texture row 0 (v = 0).
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  int ascender() const { return ascender_; }        // [px] above the baseline
  int line_height() const { return line_height_; }  // [px] baseline to baseline

  /// Appends one quad per visible glyph of the UTF-8 `text` with its baseline starting at
  /// pixel (x, y), snapped to whole pixels; returns the advance width [px]. Unknown characters
  /// are drawn as '?'.
  float Layout(std::string_view text, float x, float y, std::vector<GlyphQuad>* out) const;
  /// The advance width of `text` [px].
  float Measure(std::string_view text) const { return Layout(text, 0.0f, 0.0f, nullptr); }

  /// Texture coordinates of a fully covered texel, for solid rectangles.
  float solid_u() const { return solid_u_; }
  float solid_v() const { return solid_v_; }

 private:
  struct Glyph {
    int left = 0, top = 0, w = 0, h = 0;  // bitmap offset from the pen and size [px]
    int atlas_x = 0, atlas_y = 0;         // bitmap position in the atlas [px]
    float advance = 0.0f;                 // [px]
  };
  const Glyph& Find(char32_t c) const;

  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> pixels_;
  int ascender_ = 0, line_height_ = 0;
  std::unordered_map<char32_t, Glyph> glyphs_;
  float solid_u_ = 0.0f, solid_v_ = 0.0f;
};

}  // namespace turnlab::render::internal
