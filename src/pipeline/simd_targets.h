// Which of the SIMD targets compiled into facet's Highway kernels (raster_simd, snap_simd,
// shade_simd) this process runs: every kernel dispatches the same way, so one answer holds for all.
#pragma once

namespace facet {

// The SIMD target the dispatch picks on this CPU ("AVX2"), and every one compiled in
// ("AVX2 SSE4 SSSE3 SCALAR").
const char* simd_target_name();
const char* simd_compiled_targets();
// cap_simd_target (facet.h) is defined beside them, in simd_targets.cpp.

}  // namespace facet
