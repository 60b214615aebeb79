// FACET_HD marks the functions that the CPU pipeline and the CUDA backend (src/cuda/) share:
// shading, sampling, lighting, shadow lookups and the fixed-point raster maths are one source,
// compiled by g++ for the CPU and by nvcc for both sides (SPEC §6). Such functions live in
// headers, take plain pointers and PODs (no std::vector, no virtual calls) and use only the
// <cmath> and <algorithm> functions that CUDA also provides in device code.
#pragma once

#if defined(__CUDACC__)
#define FACET_HD __host__ __device__
#else
#define FACET_HD
#endif

namespace facet {

// ⌊x⌋ for |x| < 2^31 (not NaN): the truncation, one less where it rounded up — exactly
// int(std::floor(x)), in three instructions where the x86-64 baseline (no SSE4.1 roundss)
// expands std::floor into a dozen. The samplers and shadow lookups floor several times a pixel.
FACET_HD inline int floor_to_int(float x) {
  const int i = int(x);
  return i - int(float(i) > x);
}

}  // namespace facet
