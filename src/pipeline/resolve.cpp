// Resolve stage: linear colour per sample-grid pixel → the output Framebuffer, row band by row
// band, by resolve_pixel (pipeline/resolve_pixel.h).
#include <cmath>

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
    for (int b = 0; b < SrgbTables::kBuckets; ++b) {
      float start = float(b) / SrgbTables::kBuckets;
      int code = 0;
      while (code < 255 && t.threshold[code] <= start) ++code;
      t.bucket_code[b] = uint8_t(code);
    }
    return t;
  }();
  return tables;
}

void prepare_framebuffer(int width, int height, bool keep_linear, Framebuffer& out) {
  out.width = width;
  out.height = height;
  out.rgba8.resize(size_t(width) * height * 4);
  out.depth.resize(size_t(width) * height);
  out.linear.resize(keep_linear ? size_t(width) * height * 3 : 0);
}

void run_resolve(const std::vector<glm::vec3>& linear, const VisibilityBuffer& visibility, int ssaa,
                 float exposure, int row_begin, int row_end, Framebuffer& out) {
  const ResolveTarget target{linear.data(),
                             visibility.depth.data(),
                             visibility.width,
                             visibility.samples,
                             ssaa,
                             out.width,
                             exposure,
                             &srgb_tables(),
                             out.rgba8.data(),
                             out.depth.data(),
                             out.linear.empty() ? nullptr : out.linear.data()};
  for (int y = row_begin; y < row_end; ++y)
    for (int x = 0; x < out.width; ++x) resolve_pixel(target, x, y);
}

}  // namespace facet
