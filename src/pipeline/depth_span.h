// The depth test of a run of pixels that a triangle covers completely (an 8×8 raster block
// wholly inside it, one sample per pixel): SIMD, written once with Google Highway and compiled
// for every x86 target it has (SSE4, AVX2, AVX-512), chosen at run time. Sample j of the run
// has depth (z_row + dz_dx · float(first_offset + 256·j)) + depth_offset: the very expression,
// in the very order, that the scalar raster path evaluates, so both give the same bits.
#pragma once

#include <cstdint>

namespace facet {

// z < depths[j] → depths[j] = z, ids[j] = id.
void depth_test_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset, int count,
                     float* depths, uint32_t* ids, uint32_t id);

// depths[j] = min(depths[j], z) — depth-only passes.
void depth_min_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset, int count,
                    float* depths);

// The SIMD target the dispatch picked, and the ones compiled in ("AVX3 AVX2 SSE4 ...").
const char* simd_target_name();
const char* simd_compiled_targets();

}  // namespace facet
