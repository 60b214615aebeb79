// Raster stage: one tile's bin → that tile of the VisibilityBuffer (triangle id + depth per
// sample). Edge functions are exact 64-bit integers stepped across the tile, so coverage is
// exactly SPEC §4's: all three edges ≥ 0 after the top-left bias. Depth test LESS; triangles are
// visited in submission order, so ties keep the earlier triangle, as in OpenGL.
#include <algorithm>

#include "pipeline/stages.h"

namespace facet {

const SamplePattern& sample_pattern(int samples) {
  // D3D standard sample positions, 1/16 pixel from the centre (SPEC §4).
  static const SamplePattern patterns[4] = {
      {1, {{0, 0}}},
      {2, {{4, 4}, {-4, -4}}},
      {4, {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}}},
      {8, {{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}}},
  };
  switch (samples) {
    case 2: return patterns[1];
    case 4: return patterns[2];
    case 8: return patterns[3];
    default: return patterns[0];
  }
}

void run_raster_tile(int tile, const TileBins& bins, const std::vector<TriangleSetup>& triangles,
                     VisibilityBuffer& visibility) {
  const int tile_x0 = (tile % bins.tiles_x) * kTileSize;
  const int tile_y0 = (tile / bins.tiles_x) * kTileSize;
  const int tile_x1 = std::min(tile_x0 + kTileSize, visibility.width) - 1;
  const int tile_y1 = std::min(tile_y0 + kTileSize, visibility.height) - 1;
  const int samples = visibility.samples;
  const SamplePattern& pattern = sample_pattern(samples);
  constexpr int64_t kSampleUnit = kSubpixelScale / 16;  // pattern offsets are in 1/16 pixel

  // Clear lazily, tile by tile, just before the tile is drawn.
  for (int y = tile_y0; y <= tile_y1; ++y) {
    size_t row = (size_t(y) * visibility.width + tile_x0) * samples;
    size_t count = size_t(tile_x1 - tile_x0 + 1) * samples;
    std::fill_n(&visibility.triangle[row], count, kNoTriangle);
    std::fill_n(&visibility.depth[row], count, 1.0f);
  }

  for (uint32_t id : bins.triangles[tile]) {
    const TriangleSetup& t = triangles[id];
    const int x0 = std::max(t.min_x, tile_x0), x1 = std::min(t.max_x, tile_x1);
    const int y0 = std::max(t.min_y, tile_y0), y1 = std::min(t.max_y, tile_y1);
    if (x0 > x1 || y0 > y1) continue;
    // Edge values (with bias) at each sample of pixel (x0, y0), then stepped exactly. Depth is
    // evaluated from the plane at each sample, never accumulated, so it does not drift.
    int64_t edge_row[8][3];
    int64_t sample_x[8], sample_y[8];  // sample position relative to the plane's reference
    for (int s = 0; s < samples; ++s) {
      int64_t sx = int64_t(x0) * kSubpixelScale + kSubpixelScale / 2 + pattern.offset[s][0] * kSampleUnit;
      int64_t sy = int64_t(y0) * kSubpixelScale + kSubpixelScale / 2 + pattern.offset[s][1] * kSampleUnit;
      for (int k = 0; k < 3; ++k) edge_row[s][k] = t.a[k] * sx + t.b[k] * sy + t.c[k] + t.bias[k];
      sample_x[s] = sx - t.x_ref;
      sample_y[s] = sy - t.y_ref;
    }
    const int64_t step_x[3] = {t.a[0] * kSubpixelScale, t.a[1] * kSubpixelScale, t.a[2] * kSubpixelScale};
    const int64_t step_y[3] = {t.b[0] * kSubpixelScale, t.b[1] * kSubpixelScale, t.b[2] * kSubpixelScale};

    for (int y = y0; y <= y1; ++y) {
      uint32_t* ids = &visibility.triangle[(size_t(y) * visibility.width + x0) * samples];
      float* depths = &visibility.depth[(size_t(y) * visibility.width + x0) * samples];
      for (int s = 0; s < samples; ++s) {
        int64_t e0 = edge_row[s][0], e1 = edge_row[s][1], e2 = edge_row[s][2];
        float z_row = t.z_ref + t.dz_dy * float(sample_y[s] + int64_t(y - y0) * kSubpixelScale);
        for (int x = x0; x <= x1; ++x) {
          if ((e0 | e1 | e2) >= 0) {  // all three non-negative: the sign bits are all clear
            float z = z_row + t.dz_dx * float(sample_x[s] + int64_t(x - x0) * kSubpixelScale);
            size_t i = size_t(x - x0) * samples + s;
            if (z < depths[i]) {
              depths[i] = z;
              ids[i] = id;
            }
          }
          e0 += step_x[0];
          e1 += step_x[1];
          e2 += step_x[2];
        }
        for (int k = 0; k < 3; ++k) edge_row[s][k] += step_y[k];
      }
    }
  }
}

}  // namespace facet
