// The depth test of one row of an 8×8 raster block, one sample per pixel, for the pixels whose
// bit is set in `covered` (bit j: pixel j of the row, which starts at an 8-aligned x inside
// the tile's row, so all 8 values can be read and written back): SIMD, written once with Google
// Highway and compiled for every x86 target it has (SSE4, AVX2, AVX-512), chosen at run time.
// Pixel j has depth (z_row + dz_dx · float(first_offset + 256·j)) + depth_offset: the very
// expression, in the very order, of the scalar raster path, so both give the same bits.
#pragma once

#include <cstdint>

namespace facet {

// Covered and z < depths[j] → depths[j] = z, ids[j] = id.
void depth_test_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset,
                     uint32_t covered, float* depths, uint32_t* ids, uint32_t id);

// Covered → depths[j] = min(depths[j], z) — depth-only passes.
void depth_min_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset,
                    uint32_t covered, float* depths);

// The SIMD target the dispatch picked, and the ones compiled in ("AVX3 AVX2 SSE4 ...").
const char* simd_target_name();
const char* simd_compiled_targets();

}  // namespace facet
