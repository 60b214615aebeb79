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

// The SIMD target the dispatch picked, and the ones compiled in ("AVX3 AVX2 SSE4 ...").
const char* simd_target_name();
const char* simd_compiled_targets();

}  // namespace facet
