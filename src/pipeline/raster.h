// The coverage walk at the heart of the raster stage, shared by run_raster_tile and by the
// tests that count hits per sample: visits every sample of a triangle inside a pixel rectangle
// that the top-left rule covers, with its interpolated window depth.
#pragma once

#include <algorithm>

#include "pipeline/frame_data.h"

namespace facet {

// visit(x, y, sample, depth) for each covered sample of t in pixels [x0, x1] × [y0, y1]
// (inclusive; clipped to t's bounding box here).
template <typename Visit>
inline void rasterize_triangle(const TriangleSetup& t, int x0, int y0, int x1, int y1,
                               const SamplePattern& pattern, Visit&& visit) {
  x0 = std::max(x0, t.min_x);
  x1 = std::min(x1, t.max_x);
  y0 = std::max(y0, t.min_y);
  y1 = std::min(y1, t.max_y);
  if (x0 > x1 || y0 > y1) return;
  constexpr int64_t kSampleUnit = kSubpixelScale / 16;  // pattern offsets are in 1/16 pixel
  // Edge values (with bias) at each sample of pixel (x0, y0), then stepped exactly. Depth is
  // evaluated from the plane at each sample, never accumulated, so it does not drift.
  int64_t edge_row[8][3];
  int64_t sample_x[8], sample_y[8];  // sample position relative to the depth plane's reference
  for (int s = 0; s < pattern.count; ++s) {
    int64_t sx = int64_t(x0) * kSubpixelScale + kSubpixelScale / 2 + pattern.offset[s][0] * kSampleUnit;
    int64_t sy = int64_t(y0) * kSubpixelScale + kSubpixelScale / 2 + pattern.offset[s][1] * kSampleUnit;
    for (int k = 0; k < 3; ++k) edge_row[s][k] = t.a[k] * sx + t.b[k] * sy + t.c[k] + t.bias[k];
    sample_x[s] = sx - t.x_ref;
    sample_y[s] = sy - t.y_ref;
  }
  const int64_t step_x[3] = {t.a[0] * kSubpixelScale, t.a[1] * kSubpixelScale, t.a[2] * kSubpixelScale};
  const int64_t step_y[3] = {t.b[0] * kSubpixelScale, t.b[1] * kSubpixelScale, t.b[2] * kSubpixelScale};
  for (int y = y0; y <= y1; ++y) {
    for (int s = 0; s < pattern.count; ++s) {
      int64_t e0 = edge_row[s][0], e1 = edge_row[s][1], e2 = edge_row[s][2];
      float z_row = t.z_ref + t.dz_dy * float(sample_y[s] + int64_t(y - y0) * kSubpixelScale);
      for (int x = x0; x <= x1; ++x) {
        if ((e0 | e1 | e2) >= 0) {  // all three non-negative: no sign bit set
          visit(x, y, s, z_row + t.dz_dx * float(sample_x[s] + int64_t(x - x0) * kSubpixelScale));
        }
        e0 += step_x[0];
        e1 += step_x[1];
        e2 += step_x[2];
      }
      for (int k = 0; k < 3; ++k) edge_row[s][k] += step_y[k];
    }
  }
}

}  // namespace facet
