// 5x7 glyphs, one byte a row, bit 4 = leftmost column.
#include "render/text_overlay.hpp"

#include <algorithm>
#include <cmath>

namespace snake::render {
namespace {

struct Glyph {
  char c;
  std::uint8_t rows[7];
};

constexpr Glyph kGlyphs[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
};

const Glyph* find_glyph(char c) {
  for (const auto& g : kGlyphs)
    if (g.c == c) return &g;
  return nullptr;
}

std::uint8_t to_byte(float v) {
  return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

void draw_pass(std::vector<std::uint8_t>& rgb, int width, int height, const TextOverlay& o,
               int dx, int dy, const Color& color) {
  const std::uint8_t r = to_byte(color.x()), g = to_byte(color.y()), b = to_byte(color.z());
  const int s = std::max(1, o.scale);
  int pen = o.x + dx;
  for (char c : o.text) {
    if (const Glyph* gl = find_glyph(c)) {
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col) {
          if (!(gl->rows[row] & (0x10 >> col))) continue;
          const int x0 = pen + col * s, y0 = o.y + dy + row * s;
          for (int y = std::max(0, y0); y < std::min(height, y0 + s); ++y)
            for (int x = std::max(0, x0); x < std::min(width, x0 + s); ++x) {
              std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3u];
              p[0] = r;
              p[1] = g;
              p[2] = b;
            }
        }
    }
    pen += 6 * s;
  }
}

}  // namespace

int text_width(const std::string& text, int scale) {
  return int(text.size()) * 6 * std::max(1, scale);
}

void draw_text(std::vector<std::uint8_t>& rgb, int width, int height, const TextOverlay& o) {
  if (rgb.size() < std::size_t(width) * std::size_t(height) * 3u) return;
  const int s = std::max(1, o.scale);
  const int off = std::max(1, s / 2);
  if (o.backdrop > 0.0f && !o.text.empty()) {  // darken a padded box behind the text
    const int pad = 2 * s;
    const int x0 = std::max(0, o.x - pad), y0 = std::max(0, o.y - pad);
    const int x1 = std::min(width, o.x + text_width(o.text, s) - s + off + pad);
    const int y1 = std::min(height, o.y + 7 * s + off + pad);
    const int keep = int(std::lround(256.0f * (1.0f - std::clamp(o.backdrop, 0.0f, 1.0f))));
    for (int y = y0; y < y1; ++y) {
      std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x0)) * 3u];
      for (int x = x0; x < x1; ++x, p += 3) {
        p[0] = std::uint8_t((p[0] * keep) >> 8);
        p[1] = std::uint8_t((p[1] * keep) >> 8);
        p[2] = std::uint8_t((p[2] * keep) >> 8);
      }
    }
  }
  draw_pass(rgb, width, height, o, off, off, o.shadow);
  draw_pass(rgb, width, height, o, 0, 0, o.color);
}

}  // namespace snake::render
