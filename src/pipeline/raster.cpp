// Raster stage: one tile's bin → its TileSamples (triangle id + depth per sample). Edge
// functions are exact 64-bit integers stepped across the tile, so coverage is exactly SPEC §4's:
// all three edges ≥ 0 after the top-left bias. Depth test LESS; triangles are visited in submission
// order, so ties keep the earlier triangle, as in OpenGL.
#include "pipeline/raster.h"

#include <cstdlib>

#include "pipeline/raster_simd.h"
#include "pipeline/stages.h"

namespace facet {
namespace {

// The part of triangle t in the tile's columns [x0, x1] and rows [y0, y1] as a DepthRows from
// column first_x (raster_simd.h): a narrow span where t is at most kNarrowColumns wide there,
// else whole rows of the tile. rows.rows = 0: nothing of t in the rectangle.
static_assert(kRowSpanColumns == kTileSize, "a row span is a row of the tile");
void row_span(const TriangleSetup& t, int tile_x0, int x0, int y0, int x1, int y1,
              const SamplePattern& pattern, DepthRows& rows, int& first_x) {
  x0 = std::max(x0, t.min_x);
  x1 = std::min(x1, t.max_x);
  y0 = std::max(y0, t.min_y);
  y1 = std::min(y1, t.max_y);
  rows.rows = 0;
  if (x0 > x1 || y0 > y1) return;
  rows.narrow = x1 - x0 < kNarrowColumns;
  // A narrow span starts at t's first column, or as far right as keeps it inside the tile.
  first_x = rows.narrow ? std::min(x0, tile_x0 + kTileSize - kNarrowColumns) : tile_x0;
  const int64_t px = int64_t(first_x) * kSubpixelScale + kSubpixelScale / 2;
  const int64_t py = int64_t(y0) * kSubpixelScale + kSubpixelScale / 2;
  for (int k = 0; k < 3; ++k) {
    rows.edge[k] = int64_t(t.a[k]) * px + int64_t(t.b[k]) * py + t.c[k];
    rows.step_y[k] = int64_t(t.b[k]) * kSubpixelScale;
    rows.step_x[k] = t.a[k] * kSubpixelScale;
    rows.a[k] = t.a[k];
    rows.b[k] = t.b[k];
  }
  rows.columns = (~uint64_t(0) >> (63 - (x1 - first_x))) & (~uint64_t(0) << (x0 - first_x));
  rows.rows = y1 - y0 + 1;
  rows.samples = pattern.count;
  rows.z_ref = t.z_ref;
  rows.dz_dy = t.dz_dy;
  rows.dz_dx = t.dz_dx;
  rows.y_offset = py - depth_reference_y(t);
  rows.x_offset = int32_t(px - depth_reference_x(t));
}

// t's part of the tile [x0, x1] × [y0, y1] as row spans, span(first_x, y, rows) for each: one
// for a one-sample triangle; for MSAA, narrow ones of kNarrowColumns side by side, since the
// kernel takes no wider ones with samples. False, with nothing visited: t's edges step too far
// for the spans' 32-bit lanes.
template <typename Span>
bool row_spans(const TriangleSetup& t, int x0, int y0, int x1, int y1, const SamplePattern& pattern,
               Span&& span) {
  const int first = std::max(x0, t.min_x), last = std::min(x1, t.max_x);
  const bool whole_rows = pattern.count == 1 && last - first >= kNarrowColumns;
  const int columns = whole_rows ? kRowSpanColumns : kNarrowColumns;
  for (int k = 0; k < 3; ++k)
    if (!row_span_fits(int64_t(t.a[k]) * kSubpixelScale, t.a[k], t.b[k], columns, pattern))
      return false;
  const int step = pattern.count == 1 ? kTileSize : kNarrowColumns;
  for (int column = first; column <= last; column += step) {
    DepthRows rows;
    int first_x;
    row_span(t, x0, column, y0, std::min(last, column + step - 1), y1, pattern, rows, first_x);
    if (rows.rows > 0) span(first_x, std::max(y0, t.min_y), rows);
  }
  return true;
}

// One triangle of a tile's bin: through the masked path when it is alpha-tested (alpha is
// fetched before any depth is written), by row spans where its edges fit their lanes, else by
// the block walk.
template <typename DepthTest, typename DepthSpan, typename DepthRowSpan>
void rasterize_tile_triangle(uint32_t id, const TriangleSetup& t, int x0, int y0, int x1, int y1,
                             const SamplePattern& pattern, const ShadingData& alpha,
                             DepthTest&& depth_test, DepthSpan&& depth_span,
                             DepthRowSpan&& depth_row_span) {
  if (!(t.flags & kAlphaTested) && row_spans(t, x0, y0, x1, y1, pattern, depth_row_span)) return;
  if (t.flags & kAlphaTested) {
    rasterize_triangle(
        t, x0, y0, x1, y1, pattern, [&](int x, int y) { return alpha_passes(alpha, id, t, x, y); },
        depth_test);
  } else {
    rasterize_triangle(
        t, x0, y0, x1, y1, pattern, [](int, int) { return true; }, depth_test, depth_span);
  }
}

constexpr size_t kPrefetchAhead = 8;  // triangles: a few hundred nanoseconds of work ahead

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
          },
          [&](int x, int y, const DepthRows& rows) {
            depth_min_rows(rows, depths + out.pixel(x, y) * samples, kTileSize * samples);
          });
    return;
  }
  const std::vector<uint32_t>& bin = bins.triangles[tile];
  for (size_t i = 0; i < bin.size(); ++i) {
    // A bin skips through the frame's triangles, so the hardware prefetcher does not see the
    // next one coming; without this the first load of each triangle waits on memory.
    if (i + kPrefetchAhead < bin.size()) __builtin_prefetch(&triangles[bin[i + kPrefetchAhead]]);
    const uint32_t id = bin[i];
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
        },
        [&](int x, int y, const DepthRows& rows) {
          const size_t i = out.pixel(x, y) * samples;
          depth_test_rows(rows, depths + i, ids + i, kTileSize * samples, id);
        });
  }
}

void run_raster_tile_every_triangle(const std::vector<TriangleSetup>& triangles,
                                    const std::vector<PieceRange>& ranges, int width, int height,
                                    const TileSamples& out) {
  const int x1 = std::min(out.x0 + kTileSize, width), y1 = std::min(out.y0 + kTileSize, height);
  const SamplePattern pattern = sample_pattern(1);
  for (int y = out.y0; y < y1; ++y) {
    for (int x = out.x0; x < x1; ++x) {
      uint32_t nearest = kNoTriangle;
      float nearest_depth = 1.0f;
      for (const PieceRange& range : ranges)
        for (uint32_t id = range.begin; id < range.end; ++id) {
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
