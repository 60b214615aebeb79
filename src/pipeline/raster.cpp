// Raster stage: one tile's bin → its TileSamples (triangle id + depth per sample). Edge
// functions are exact 64-bit integers stepped across the tile, so coverage is exactly SPEC §4's:
// all three edges ≥ 0 after the top-left bias. Depth test LESS; triangles are visited in submission
// order, so ties keep the earlier triangle, as in OpenGL.
#include "pipeline/raster.h"

#include "pipeline/depth_span.h"
#include "pipeline/stages.h"

namespace facet {
namespace {

// One triangle of a tile's bin, through the masked path when it is alpha-tested: alpha is
// fetched before any depth is written.
template <typename DepthTest, typename DepthSpan>
void rasterize_tile_triangle(uint32_t id, const TriangleSetup& t, int x0, int y0, int x1, int y1,
                             const SamplePattern& pattern, const ShadingData& alpha,
                             DepthTest&& depth_test, DepthSpan&& depth_span) {
  if (t.flags & kAlphaTested) {
    rasterize_triangle(
        t, x0, y0, x1, y1, pattern, [&](int x, int y) { return alpha_passes(alpha, id, t, x, y); },
        depth_test);
  } else {
    rasterize_triangle(
        t, x0, y0, x1, y1, pattern, [](int, int) { return true; }, depth_test, depth_span);
  }
}

}  // namespace

void run_raster_tile(int tile, const TileBins& bins, const std::vector<TriangleSetup>& triangles,
                     const ShadingData& alpha, int width, int height, const TileSamples& out) {
  const int tile_x0 = out.x0, tile_y0 = out.y0;
  const int tile_x1 = std::min(tile_x0 + kTileSize, width) - 1;
  const int tile_y1 = std::min(tile_y0 + kTileSize, height) - 1;
  const int samples = out.samples;
  const SamplePattern& pattern = sample_pattern(samples);

  // Clear lazily, tile by tile, just before the tile is drawn.
  if (out.ids) std::fill_n(out.ids, kTilePixels * samples, kNoTriangle);
  std::fill_n(out.depth, kTilePixels * samples, 1.0f);

  uint32_t* ids = out.ids;
  float* depths = out.depth;
  if (ids == nullptr) {
    // Depth only (shadow maps): no ids to keep.
    for (uint32_t id : bins.triangles[tile])
      rasterize_tile_triangle(
          id, triangles[id], tile_x0, tile_y0, tile_x1, tile_y1, pattern, alpha,
          [&](int x, int y, int s, float z) {
            size_t i = out.pixel(x, y) * samples + s;
            if (z < depths[i]) depths[i] = z;
          },
          [&](int x_block, int y, const DepthBlock& block) {
            depth_min_block(block, depths + out.pixel(x_block, y), kTileSize);
          });
    return;
  }
  for (uint32_t id : bins.triangles[tile]) {
    rasterize_tile_triangle(
        id, triangles[id], tile_x0, tile_y0, tile_x1, tile_y1, pattern, alpha,
        [&](int x, int y, int s, float z) {
          size_t i = out.pixel(x, y) * samples + s;
          if (z < depths[i]) {
            depths[i] = z;
            ids[i] = id;
          }
        },
        [&](int x_block, int y, const DepthBlock& block) {
          const size_t i = out.pixel(x_block, y);
          depth_test_block(block, depths + i, ids + i, kTileSize, id);
        });
  }
}

void run_raster_tile_every_triangle(const std::vector<TriangleSetup>& triangles, int width,
                                    int height, const TileSamples& out) {
  const int x1 = std::min(out.x0 + kTileSize, width), y1 = std::min(out.y0 + kTileSize, height);
  const SamplePattern pattern = sample_pattern(1);
  for (int y = out.y0; y < y1; ++y) {
    for (int x = out.x0; x < x1; ++x) {
      uint32_t nearest = kNoTriangle;
      float nearest_depth = 1.0f;
      for (uint32_t id = 0; id < triangles.size(); ++id) {
        const TriangleSetup& t = triangles[id];
        if (!sample_coverage(t, x, y, pattern)) continue;
        const float z = depth_in_row(t, depth_row(t, y), x);
        if (z < nearest_depth) {
          nearest_depth = z;
          nearest = id;
        }
      }
      out.ids[out.pixel(x, y)] = nearest;
      out.depth[out.pixel(x, y)] = nearest_depth;
    }
  }
}

}  // namespace facet
