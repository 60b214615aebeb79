// Text drawn into a frame by facet itself, for the viewer's HUD and help: stb_easy_font turns
// each line into axis-aligned quads (this is the only file that uses it), which are filled into
// the RGBA bytes at an integer scale over a darkened box.
#pragma once

#include <string>
#include <vector>

#include "facet/facet.h"

namespace facet {

class TextOverlay {
 public:
  // Draws `lines` (a tab starts the next column; columns line up across lines) with their box's
  // top-left corner at (x, y) pixels; x or y < 0 count from the right or bottom edge instead (-1 =
  // flush). scale: pixels per font unit (1 = 12 px lines).
  void draw(Framebuffer& frame, int x, int y, const std::vector<std::string>& lines, int scale);

  // Size in pixels of the box `draw` would fill.
  void measure(const std::vector<std::string>& lines, int scale, int& width, int& height);

  static constexpr int kLineHeight = 12;  // stb_easy_font's line spacing in font units
  static constexpr int kPadding = 4;      // font units of box around the text
  static constexpr int kColumnGap = 10;   // font units between tab-separated columns

 private:
  int text_width(const std::string& text);
  void layout(const std::vector<std::string>& lines);  // fills columns_
  void draw_cell(Framebuffer& frame, int x, int y, const std::string& text, int scale);

  std::vector<char> text_;    // stb_easy_font wants a mutable string
  std::vector<char> quads_;   // its vertex buffer: 4 vertices × 16 bytes per quad, reused
  std::vector<int> columns_;  // font units per column, the gap before it included
};

}  // namespace facet
