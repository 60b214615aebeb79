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
