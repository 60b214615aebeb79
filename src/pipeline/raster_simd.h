// The coverage and depth test of one 8×8 raster block of a one-sample triangle: SIMD, written
// once with Google Highway and compiled for every x86 target it has (SSE4, AVX2, AVX-512),
// chosen at run time. The block's rows are 8 pixels starting at an 8-aligned x inside the
// tile's row, `stride` floats apart, so whole rows can be read and written back.
// Coverage is the raster's exact integer test (all three biased edges ≥ 0), in 64-bit lanes;
// pixel j of row r has depth (z_row[r] + dz_dx · float(first_offset + 256·j)) + depth_offset:
// the very expressions, in the very order, of the scalar raster path, so both give the same bits.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "pipeline/frame_data.h"

namespace facet {

struct DepthBlock {
  // The three biased edge values at the centre of the block's first pixel (its row 0, column
  // 0), and their steps per pixel along x and y.
  int64_t edge[3], step_x[3], step_y[3];
  uint32_t columns;  // bit j: column j lies in the range the walk covers
  int rows;          // 1..8
  bool inside;       // the whole block is inside all three edges: no edge test needed
  float z_row[8];    // depth_row of each row
  float dz_dx, depth_offset;
  int32_t first_offset;
};

// Covered and z < depth → depth = z, id = `id`.
void depth_test_block(const DepthBlock& block, float* depths, uint32_t* ids, size_t stride,
                      uint32_t id);

// Covered → depth = min(depth, z) — depth-only passes.
void depth_min_block(const DepthBlock& block, float* depths, size_t stride);

// The rows of a triangle within its tile, in vectors of 32-bit lanes, one lane per sample:
// whole rows of the tile (kRowSpanColumns pixels) or kNarrowColumns of them for a narrow
// triangle, so that a small triangle costs a vector or two per row where the block walk would
// test every 8×8 block its box touches (four for a few pixels across a block corner). A row's
// pixels lie `samples` floats apart, their samples side by side (TileSamples' layout).
// Each row's edge values are exact in int64 at the pixel centres; a lane adds, in 32 bits, its
// column's j·step_x and its sample's a·ox + b·oy to the row's value clamped to ±2^30. When
// row_span_fits holds (what is added stays below 2^30 in size) the sum keeps the sign of the exact
// value and never overflows; other triangles take the block walk. Depths are the scalar path's
// expressions, as in DepthBlock.
constexpr int kRowSpanColumns = 64;
// A narrow span's columns all lie within its first kNarrowColumns: its rows are read and
// written kNarrowColumns at a time, one vector on AVX-512, whatever the tile column it starts at.
constexpr int kNarrowColumns = 16;
constexpr int64_t kRowSpanLimit = int64_t(1) << 30;
struct DepthRows {
  int64_t edge[3];     // biased edge values at the centre of pixel (column 0, row 0)
  int64_t step_y[3];   // per row
  int32_t step_x[3];   // per column
  int32_t a[3], b[3];  // per subpixel along x and y: sample s adds a·ox_s + b·oy_s
  uint64_t columns;    // bit j: column j lies in the range the walk covers
  bool narrow;         // columns only below kNarrowColumns
  int rows;            // 1..kTileSize
  int samples;         // 1, 2, 4 or 8: sample_pattern(samples)'s positions
  // Row r's depth is (z_ref + dz_dy · float(y_offset + 256·r)), depth_row's; pixel j adds
  // dz_dx · float(x_offset + 256·j), then sample s its sample_depth_offset.
  float z_ref, dz_dy, dz_dx;
  int64_t y_offset;
  int32_t x_offset;
};

// Whether an edge with these steps stays within the lanes' range over `columns` columns of
// `pattern`'s samples: (columns − 1)·|step_x| + max_s |a·ox_s + b·oy_s| < kRowSpanLimit.
inline bool row_span_fits(int64_t step_x, int32_t a, int32_t b, int columns,
                          const SamplePattern& pattern) {
  int64_t sample_reach = 0;
  for (int s = 0; s < pattern.count; ++s) {
    const int64_t offset = int64_t(a) * (pattern.offset[s][0] * kSampleUnit) +
                           int64_t(b) * (pattern.offset[s][1] * kSampleUnit);
    sample_reach = std::max(sample_reach, offset < 0 ? -offset : offset);
  }
  const int64_t step = step_x < 0 ? -step_x : step_x;
  return (columns - 1) * step + sample_reach < kRowSpanLimit;
}

// `stride`: floats from a row's first sample to the next row's.
void depth_test_rows(const DepthRows& rows, float* depths, uint32_t* ids, size_t stride,
                     uint32_t id);
void depth_min_rows(const DepthRows& rows, float* depths, size_t stride);

}  // namespace facet
