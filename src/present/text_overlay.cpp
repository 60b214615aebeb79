// Fills stb_easy_font's quads into an RGBA frame. The font is vector-free: every glyph is a few
// rectangles, so "rasterizing" is filling rectangles, clipped to the frame.
#include "present/text_overlay.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace facet {
namespace {

// About 270 bytes per character (stb_easy_font.h): room for a 200-character line.
constexpr size_t kQuadBufferBytes = 64 * 1024;
constexpr int kBytesPerVertex = 16;  // float x, y, z; uint8 rgba

// Multiplies the box's colour by this (in 8-bit sRGB): dark enough for white text on a
// white floor, light enough to keep the scene visible behind.
constexpr int kBoxDim = 90;  // of 256

void darken(Framebuffer& frame, int x0, int y0, int x1, int y1) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, frame.width), y1 = std::min(y1, frame.height);
  for (int y = y0; y < y1; ++y) {
    uint8_t* p = frame.rgba8.data() + (size_t(y) * frame.width + x0) * 4;
    for (int x = x0; x < x1; ++x, p += 4)
      for (int c = 0; c < 3; ++c) p[c] = uint8_t(p[c] * kBoxDim >> 8);
  }
}

void fill(Framebuffer& frame, int x0, int y0, int x1, int y1, const uint8_t colour[3]) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, frame.width), y1 = std::min(y1, frame.height);
  for (int y = y0; y < y1; ++y) {
    uint8_t* p = frame.rgba8.data() + (size_t(y) * frame.width + x0) * 4;
    for (int x = x0; x < x1; ++x, p += 4) std::memcpy(p, colour, 3);
  }
}

}  // namespace

int TextOverlay::text_width(const std::string& text) {
  text_.assign(text.begin(), text.end());
  text_.push_back('\0');
  return stb_easy_font_width(text_.data());
}

void TextOverlay::layout(const std::vector<std::string>& lines) {
  columns_.clear();
  for (const std::string& line : lines) {
    size_t column = 0, begin = 0;
    for (;;) {
      const size_t tab = line.find('\t', begin);
      const std::string cell = line.substr(begin, tab == std::string::npos ? tab : tab - begin);
      if (columns_.size() <= column) columns_.push_back(0);
      columns_[column] = std::max(columns_[column], text_width(cell) + (column ? kColumnGap : 0));
      if (tab == std::string::npos) break;
      begin = tab + 1;
      ++column;
    }
  }
}

void TextOverlay::measure(const std::vector<std::string>& lines, int scale, int& width,
                          int& height) {
  layout(lines);
  int text = 0;
  for (int column : columns_) text += column;
  width = (text + 2 * kPadding) * scale;
  height = (int(lines.size()) * kLineHeight + 2 * kPadding - 2) * scale;
}

void TextOverlay::draw_cell(Framebuffer& frame, int x, int y, const std::string& text, int scale) {
  static constexpr uint8_t kWhite[3] = {235, 235, 235};
  quads_.resize(kQuadBufferBytes);
  text_.assign(text.begin(), text.end());
  text_.push_back('\0');
  const int quads =
      stb_easy_font_print(0, 0, text_.data(), nullptr, quads_.data(), int(quads_.size()));
  for (int q = 0; q < quads; ++q) {
    float lo[2] = {1e9f, 1e9f}, hi[2] = {-1e9f, -1e9f};
    for (int v = 0; v < 4; ++v) {
      float xy[2];
      std::memcpy(xy, quads_.data() + (q * 4 + v) * kBytesPerVertex, sizeof xy);
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], xy[k]), hi[k] = std::max(hi[k], xy[k]);
    }
    // Quad corners sit on whole font units, so the rectangle is exact at any integer scale.
    fill(frame, x + int(lo[0] * scale), y + int(lo[1] * scale), x + int(hi[0] * scale),
         y + int(hi[1] * scale), kWhite);
  }
}

void TextOverlay::draw(Framebuffer& frame, int x, int y, const std::vector<std::string>& lines,
                       int scale) {
  if (lines.empty() || frame.width <= 0 || frame.height <= 0) return;
  int width, height;
  measure(lines, scale, width, height);
  if (x < 0) x = frame.width - width + x + 1;
  if (y < 0) y = frame.height - height + y + 1;
  darken(frame, x, y, x + width, y + height);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    int cell_x = x + kPadding * scale;
    const int cell_y = y + (kPadding + int(i) * kLineHeight) * scale;
    size_t column = 0, begin = 0;
    for (;;) {
      const size_t tab = line.find('\t', begin);
      const int gap = column ? kColumnGap * scale : 0;
      draw_cell(frame, cell_x + gap, cell_y,
                line.substr(begin, tab == std::string::npos ? tab : tab - begin), scale);
      if (tab == std::string::npos) break;
      cell_x += columns_[column] * scale;
      begin = tab + 1;
      ++column;
    }
  }
}

}  // namespace facet
