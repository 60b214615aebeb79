// The coverage and depth test of one 8×8 raster block of a one-sample triangle: SIMD, written
// once with Google Highway and compiled for every x86 target it has (SSE4, AVX2, AVX-512),
// chosen at run time. The block's rows are 8 pixels starting at an 8-aligned x inside the
// tile's row, `stride` floats apart, so whole rows can be read and written back.
// Coverage is the raster's exact integer test (all three biased edges ≥ 0), in 64-bit lanes;
// pixel j of row r has depth (z_row[r] + dz_dx · float(first_offset + 256·j)) + depth_offset:
// the very expressions, in the very order, of the scalar raster path, so both give the same bits.
#pragma once

#include <cstddef>
#include <cstdint>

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

// The rows of a one-sample triangle within its tile, whole rows of the tile (kRowSpanColumns
// pixels), or kNarrowColumns of them for a narrow triangle, in vectors of 32-bit lanes: a small
// triangle costs a vector per row, where the block
// walk would test every 8×8 block its box touches (four for a few pixels across a block corner).
// Each row's edge values are exact in int64; the lanes add j·step_x (j < kRowSpanColumns) in 32
// bits to the row's value clamped to ±2^30: with |step_x|·(kRowSpanColumns − 1) < 2^30 the sum
// keeps the sign of the exact value, and no sum overflows. Steeper triangles (edges more than
// 256 pixels tall) take the block walk. Depths are the scalar path's expressions, as in
// DepthBlock.
constexpr int kRowSpanColumns = 64;
constexpr int32_t kRowSpanMaxStep = (int32_t(1) << 30) / kRowSpanColumns;
// A narrow span's columns all lie within its first kNarrowColumns: its rows are read and
// written kNarrowColumns at a time, one vector on AVX-512, whatever the tile column it starts at.
constexpr int kNarrowColumns = 16;
struct DepthRows {
  int64_t edge[3];    // biased edge values at the centre of pixel (column 0, row 0)
  int64_t step_y[3];  // per row
  int32_t step_x[3];  // per column: |step_x| < kRowSpanMaxStep
  uint64_t columns;   // bit j: column j lies in the range the walk covers
  bool narrow;        // columns only below kNarrowColumns
  int rows;           // 1..kTileSize
  // Row r's depth is (z_ref + dz_dy · float(y_offset + 256·r)), depth_row's; pixel j adds
  // dz_dx · float(x_offset + 256·j), then depth_offset.
  float z_ref, dz_dy, dz_dx, depth_offset;
  int64_t y_offset;
  int32_t x_offset;
};
void depth_test_rows(const DepthRows& rows, float* depths, uint32_t* ids, size_t stride,
                     uint32_t id);
void depth_min_rows(const DepthRows& rows, float* depths, size_t stride);

}  // namespace facet
