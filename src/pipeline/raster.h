// The coverage walk at the heart of the raster stage, shared by run_raster_tile and by the
// tests that count hits per sample: visits every sample of a triangle inside a pixel rectangle
// that the top-left rule covers, with its interpolated window depth.
#pragma once

#include <algorithm>
#include <type_traits>

#include "core/hd.h"
#include "pipeline/frame_data.h"
#include "pipeline/raster_simd.h"

namespace facet {

// Pixels are walked in blocks of kRasterBlock × kRasterBlock for trivial accept and reject.
constexpr int kRasterBlock = 8;

// For each pixel of t in [x0, x1] × [y0, y1] (inclusive; clipped to t's bounding box here) with
// at least one covered sample, asks pixel_passes(x, y) once — the masked path of alpha-tested
// triangles, evaluated at the pixel centre like the shading — and if it passes calls
// visit(x, y, sample, depth) for each covered sample.
//
// With one sample per pixel, each block may instead go whole to span(x_block, y, block): the
// block's edge values and depths from its first row y and 8-aligned column x_block, whose
// coverage and depths are exactly what visit() would have been given (raster_simd.h), so that
// they can be tested with SIMD. NoSpan: never.
struct NoSpan {};

// The exact maths of coverage and depth, shared with the CUDA raster (core/hd.h), which evaluates
// them per pixel where the walk below steps them; both give the same bits.
// Window depth at the centre of pixel (x, y): the row's depth, then the step along the row.
FACET_HD inline float depth_row(const TriangleSetup& t, int y) {
  return t.z_ref +
         t.dz_dy * float(int64_t(y) * kSubpixelScale + kSubpixelScale / 2 - depth_reference_y(t));
}
FACET_HD inline float depth_in_row(const TriangleSetup& t, float z_row, int x) {
  return z_row +
         t.dz_dx * float(int64_t(x) * kSubpixelScale + kSubpixelScale / 2 - depth_reference_x(t));
}
// What sample s adds to the pixel centre's depth.
FACET_HD inline float sample_depth_offset(const TriangleSetup& t, const SamplePattern& pattern,
                                          int s) {
  return t.dz_dx * float(pattern.offset[s][0] * kSampleUnit) +
         t.dz_dy * float(pattern.offset[s][1] * kSampleUnit);
}
// Bit s set when sample s of pixel (x, y) is inside t (all three biased edges ≥ 0).
FACET_HD inline unsigned sample_coverage(const TriangleSetup& t, int x, int y,
                                         const SamplePattern& pattern) {
  const int64_t px = int64_t(x) * kSubpixelScale + kSubpixelScale / 2;
  const int64_t py = int64_t(y) * kSubpixelScale + kSubpixelScale / 2;
  unsigned mask = 0;
  for (int s = 0; s < pattern.count; ++s) {
    const int64_t sx = px + pattern.offset[s][0] * kSampleUnit;
    const int64_t sy = py + pattern.offset[s][1] * kSampleUnit;
    bool inside = true;
    for (int k = 0; k < 3; ++k)
      inside = inside && int64_t(t.a[k]) * sx + int64_t(t.b[k]) * sy + t.c[k] >= 0;
    mask |= unsigned(inside) << s;
  }
  return mask;
}

template <typename PixelTest, typename Visit, typename Span = NoSpan>
FACET_HD inline void rasterize_triangle(const TriangleSetup& t, int x0, int y0, int x1, int y1,
                                        const SamplePattern& pattern, PixelTest&& pixel_passes,
                                        Visit&& visit, Span&& span = NoSpan{}) {
  constexpr bool kSpans = !std::is_same_v<std::decay_t<Span>, NoSpan>;
  x0 = std::max(x0, t.min_x);
  x1 = std::min(x1, t.max_x);
  y0 = std::max(y0, t.min_y);
  y1 = std::min(y1, t.max_y);
  if (x0 > x1 || y0 > y1) return;
  const int samples = pattern.count;
  // Edge values (with bias) at the centre of pixel (x0, y0), stepped exactly by whole pixels;
  // each sample adds its constant offset. Depth comes from the plane at each pixel, never
  // accumulated, so it does not drift.
  const int64_t cx = int64_t(x0) * kSubpixelScale + kSubpixelScale / 2;
  const int64_t cy = int64_t(y0) * kSubpixelScale + kSubpixelScale / 2;
  int64_t row[3], sample_offset[8][3];
  float depth_offset[8];
  for (int k = 0; k < 3; ++k) row[k] = int64_t(t.a[k]) * cx + int64_t(t.b[k]) * cy + t.c[k];
  for (int s = 0; s < samples; ++s) {
    int64_t ox = pattern.offset[s][0] * kSampleUnit, oy = pattern.offset[s][1] * kSampleUnit;
    for (int k = 0; k < 3; ++k) sample_offset[s][k] = int64_t(t.a[k]) * ox + int64_t(t.b[k]) * oy;
    depth_offset[s] = sample_depth_offset(t, pattern, s);
  }
  const int64_t step_x[3] = {int64_t(t.a[0]) * kSubpixelScale, int64_t(t.a[1]) * kSubpixelScale,
                             int64_t(t.a[2]) * kSubpixelScale};
  const int64_t step_y[3] = {int64_t(t.b[0]) * kSubpixelScale, int64_t(t.b[1]) * kSubpixelScale,
                             int64_t(t.b[2]) * kSubpixelScale};
  const int64_t x_ref = depth_reference_x(t);
  // How far an edge value can rise or fall from a block's first pixel centre to any sample of the
  // block: the block's extent along the edge's gradient plus the sample offsets.
  int64_t block_rise[3], block_fall[3];
  for (int k = 0; k < 3; ++k) {
    int64_t rise = 0, fall = 0;
    for (int s = 0; s < samples; ++s) {
      rise = std::max(rise, sample_offset[s][k]);
      fall = std::min(fall, sample_offset[s][k]);
    }
    const int64_t span_x = step_x[k] * (kRasterBlock - 1), span_y = step_y[k] * (kRasterBlock - 1);
    block_rise[k] = rise + std::max<int64_t>(0, span_x) + std::max<int64_t>(0, span_y);
    block_fall[k] = fall + std::min<int64_t>(0, span_x) + std::min<int64_t>(0, span_y);
  }
  const unsigned all_samples = (1u << samples) - 1;

  // Walk 8×8-pixel blocks: a block wholly outside one edge is skipped, a block wholly inside all
  // three is covered without a test per sample, and only blocks on an edge test each sample.
  for (int by = y0; by <= y1; by = (by & ~(kRasterBlock - 1)) + kRasterBlock) {
    const int by1 = std::min(y1, (by & ~(kRasterBlock - 1)) + kRasterBlock - 1);
    for (int bx = x0; bx <= x1; bx = (bx & ~(kRasterBlock - 1)) + kRasterBlock) {
      const int bx1 = std::min(x1, (bx & ~(kRasterBlock - 1)) + kRasterBlock - 1);
      int64_t e_block[3];
      bool outside = false, inside = true;
      for (int k = 0; k < 3; ++k) {
        e_block[k] = row[k] + step_x[k] * (bx - x0) + step_y[k] * (by - y0);
        outside = outside || e_block[k] + block_rise[k] < 0;
        inside = inside && e_block[k] + block_fall[k] >= 0;
      }
      if (outside) continue;
      if constexpr (kSpans) {
        if (samples == 1) {
          const int x_block = bx & ~(kRasterBlock - 1);
          DepthBlock block;
          for (int k = 0; k < 3; ++k) {
            block.edge[k] = e_block[k] + sample_offset[0][k] - step_x[k] * (bx - x_block);
            block.step_x[k] = step_x[k];
            block.step_y[k] = step_y[k];
          }
          block.columns = ((2u << (bx1 - x_block)) - 1) & ~((1u << (bx - x_block)) - 1);
          block.rows = by1 - by + 1;
          block.inside = inside;
          for (int r = 0; r < block.rows; ++r) block.z_row[r] = depth_row(t, by + r);
          block.dz_dx = t.dz_dx;
          block.depth_offset = depth_offset[0];
          block.first_offset = int32_t(cx - x_ref + int64_t(x_block - x0) * kSubpixelScale);
          span(x_block, by, block);
          continue;
        }
      }
      for (int y = by; y <= by1; ++y) {
        int64_t e0 = e_block[0] + step_y[0] * (y - by), e1 = e_block[1] + step_y[1] * (y - by),
                e2 = e_block[2] + step_y[2] * (y - by);
        const float z_row = depth_row(t, y);
        for (int x = bx; x <= bx1; ++x) {
          unsigned mask = all_samples;
          if (!inside) {
            mask = 0;
            for (int s = 0; s < samples; ++s) {
              // All three non-negative exactly when no sign bit is set in their OR.
              int64_t any_negative = (e0 + sample_offset[s][0]) | (e1 + sample_offset[s][1]) |
                                     (e2 + sample_offset[s][2]);
              mask |= unsigned(any_negative >= 0) << s;
            }
          }
          if (mask && pixel_passes(x, y)) {
            const float z = depth_in_row(t, z_row, x);
            for (int s = 0; s < samples; ++s)
              if (mask & (1u << s)) visit(x, y, s, z + depth_offset[s]);
          }
          e0 += step_x[0];
          e1 += step_x[1];
          e2 += step_x[2];
        }
      }
    }
  }
}

// Every covered sample, with no per-pixel test.
template <typename Visit>
FACET_HD inline void rasterize_triangle(const TriangleSetup& t, int x0, int y0, int x1, int y1,
                                        const SamplePattern& pattern, Visit&& visit) {
  rasterize_triangle(
      t, x0, y0, x1, y1, pattern, [](int, int) { return true; }, visit);
}

}  // namespace facet
