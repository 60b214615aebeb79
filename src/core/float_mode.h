// The floating-point mode frames render in: subnormal (denormal) results flushed to zero and
// subnormal inputs read as zero (x86 MXCSR FTZ and DAZ), as llvmpipe and GPU shader cores run.
//
// Why: on this hardware an SSE multiply whose result underflows to a subnormal takes a microcode
// assist, ~35 ns instead of ~1 (measured in a loop of mulps). Shading meets such values for real
// (a specular max(0, n·h)^Ns of 0.05^32 is 2e-42), and GCC's vectoriser packs glm::vec3 maths
// into four-lane operations whose fourth lane is whatever the stack held, often an integer whose
// bits read as a subnormal: seed.json's shade stage took once or twice as long depending
// only on the stack layout of the caller. Values below 1.2e-38 do not change an 8-bit image, and
// every thread of a frame uses the same mode, so images stay identical for every thread count.
#pragma once

#if defined(__SSE2__) || defined(_M_X64)
#include <xmmintrin.h>
#define FACET_HAS_MXCSR 1
#endif

namespace facet {

#ifdef FACET_HAS_MXCSR
constexpr unsigned kMxcsrFlushToZero = 0x8000, kMxcsrDenormalsAreZero = 0x0040;

// Sets the mode on the calling thread for good (the worker pool's own threads).
inline void set_denormals_are_zero() {
  _mm_setcsr(_mm_getcsr() | kMxcsrFlushToZero | kMxcsrDenormalsAreZero);
}

// Sets the mode on the calling thread for one scope, and gives the caller its own back.
class DenormalsAreZero {
 public:
  DenormalsAreZero() : saved_(_mm_getcsr()) { set_denormals_are_zero(); }
  ~DenormalsAreZero() { _mm_setcsr(saved_); }
  DenormalsAreZero(const DenormalsAreZero&) = delete;
  DenormalsAreZero& operator=(const DenormalsAreZero&) = delete;

 private:
  unsigned saved_;
};
#else
inline void set_denormals_are_zero() {}
class DenormalsAreZero {};
#endif

}  // namespace facet
