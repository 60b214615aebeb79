// Resolve stage: linear colour per sample-grid pixel → the output Framebuffer, by
// resolve_pixel (pipeline/resolve_pixel.h): one tile's output pixels from that tile's samples,
// or any rectangle from the whole grid's, and the background of a tile nothing touches.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "pipeline/resolve_pixel.h"
#include "pipeline/stages.h"

namespace facet {

const SrgbTables& srgb_tables() {
  static const SrgbTables tables = [] {
    SrgbTables t;
    for (int k = 0; k < 255; ++k) {
      double e = (k + 0.5) / 255.0;
      t.threshold[k] = float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    }
    t.threshold[255] = INFINITY;
    for (int b = 0; b <= SrgbTables::kBuckets; ++b) {
      float start = float(b) / SrgbTables::kBuckets;
      int code = 0;
      while (code < 255 && t.threshold[code] <= start) ++code;
      t.bucket_code[b] = uint8_t(code);
    }
    return t;
  }();
  return tables;
}

void prepare_framebuffer(const RenderOptions& options, Framebuffer& out) {
  const size_t pixels = size_t(options.width) * options.height;
  out.width = options.width;
  out.height = options.height;
  // Colour and window depth always; the others as asked.
  for (size_t i = 0; i < EnumNames<Aov>::kNames.size(); ++i) {
    const Aov aov = Aov(i);
    const bool wanted = aov == Aov::kColor || aov == Aov::kWindowDepth || options.wants(aov);
    visit_output(out, aov, [&](auto& buffer, int channels) {
      buffer.resize(wanted ? pixels * size_t(channels) : 0);
    });
  }
}

namespace {

void resolve_rect(const ResolveTarget& target, const PixelRect& rect) {
  for (int y = rect.y0; y < rect.y1; ++y)
    for (int x = rect.x0; x < rect.x1; ++x) resolve_pixel(target, x, y);
}

// The output rows of a tile are a framebuffer row apart: a stride the hardware prefetchers do
// not follow, so each row's lines would be fetched for writing one miss at a time. Asking for
// them four rows ahead overlaps the misses (a quarter off seed.json's resolve when it was
// added).
void prefetch_row(const Framebuffer& out, size_t first, int pixels) {
  for (int i = 0; i < pixels * 4; i += 64) {
    __builtin_prefetch(&out.rgba8[first * 4 + i], 1);
    __builtin_prefetch(reinterpret_cast<const char*>(&out.depth[first]) + i, 1);
  }
}

void put_background(const BackgroundPixel& pixel, size_t o, Framebuffer& out) {
  std::memcpy(&out.rgba8[o * 4], pixel.rgba8, 4);
  out.depth[o] = pixel.depth;
  if (!out.linear.empty()) std::memcpy(&out.linear[o * 3], pixel.linear, sizeof pixel.linear);
}

// Into `out` from a grid of samples `grid_width` pixels wide with `samples` depths each.
ResolveTarget resolve_target(const glm::vec3* linear, const float* depth, int grid_width,
                             int samples, const ResolveOptions& look, Framebuffer& out) {
  ResolveTarget target{linear,
                       depth,
                       grid_width,
                       samples,
                       look.ssaa,
                       out.width,
                       look.exposure,
                       &srgb_tables(),
                       out.rgba8.data(),
                       out.depth.data(),
                       out.linear.empty() ? nullptr : out.linear.data()};
  target.transparent = look.transparent;
  return target;
}

}  // namespace

ResolveOptions resolve_options(const RenderOptions& options) {
  return {options.ssaa, options.exposure, options.transparent_background};
}

void run_resolve_tile(const TileSamples& tile, const glm::vec3* linear, const ResolveOptions& look,
                      const BackgroundPixel& background, const PixelRect& rect, Framebuffer& out) {
  ResolveTarget target = resolve_target(linear, tile.depth, kTileSize, tile.samples, look, out);
  target.grid_x0 = tile.x0;
  target.grid_y0 = tile.y0;
  if (look.ssaa != 1 || tile.samples != 1) return resolve_rect(target, rect);
  // One sample per output pixel: a pixel that sees nothing resolves to the background pixel,
  // which resolve_background computed by resolve_pixel itself.
  for (int y = rect.y0; y < rect.y1; ++y) {
    if (y + 4 < rect.y1) prefetch_row(out, size_t(y + 4) * out.width + rect.x0, rect.x1 - rect.x0);
    for (int x = rect.x0; x < rect.x1; ++x) {
      if (tile.ids[tile.pixel(x, y)] == kNoTriangle)
        put_background(background, size_t(y) * out.width + x, out);
      else
        resolve_pixel(target, x, y);
    }
  }
}

void run_resolve(const std::vector<glm::vec3>& linear, const VisibilityBuffer& visibility,
                 const ResolveOptions& look, const PixelRect& rect, Framebuffer& out) {
  resolve_rect(resolve_target(linear.data(), visibility.depth.data(), visibility.width,
                              visibility.samples, look, out),
               rect);
}

BackgroundPixel resolve_background(glm::vec3 background, int samples, const ResolveOptions& look) {
  // resolve_pixel itself, on one pixel's worth of background samples, so that a tile no
  // triangle touches gets exactly the bytes the full resolve would write. A grid width of 0
  // makes every row of the ssaa×ssaa block read the same ssaa samples.
  glm::vec3 linear[kTileSize];
  float depth[kTileSize * 8];
  std::fill_n(linear, look.ssaa, background);
  std::fill_n(depth, look.ssaa * samples, 1.0f);
  BackgroundPixel pixel;
  ResolveTarget target{linear,        depth,          0,           samples,      look.ssaa,   1,
                       look.exposure, &srgb_tables(), pixel.rgba8, &pixel.depth, pixel.linear};
  target.transparent = look.transparent;
  resolve_pixel(target, 0, 0);
  return pixel;
}

void fill_background(const BackgroundPixel& pixel, const PixelRect& rect, Framebuffer& out) {
  // One row of the rectangle (at most a tile wide) built once, then copied row by row.
  uint8_t row_rgba8[kTileSize * 4];
  const int width = std::min(rect.x1 - rect.x0, kTileSize);
  for (int x = 0; x < width; ++x) std::memcpy(&row_rgba8[x * 4], pixel.rgba8, 4);
  for (int y = rect.y0; y < rect.y1; ++y) {
    const size_t row = size_t(y) * out.width;
    if (y + 4 < rect.y1) prefetch_row(out, size_t(y + 4) * out.width + rect.x0, width);
    std::memcpy(&out.rgba8[(row + rect.x0) * 4], row_rgba8, size_t(width) * 4);
    std::fill_n(&out.depth[row + rect.x0], width, pixel.depth);
    if (!out.linear.empty())
      for (int x = rect.x0; x < rect.x0 + width; ++x)
        std::memcpy(&out.linear[(row + x) * 3], pixel.linear, sizeof pixel.linear);
  }
}

}  // namespace facet
