// The processor time of a piece of work, for the loaders' linear-time checks (issue 21): the
// least of three runs, so that a busy machine slows no verdict.
#pragma once

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <functional>

#include "support/test_support.h"

namespace facet::test {

// Processor seconds of work(), the least of three runs.
inline double cpu_seconds(const std::function<void()>& work) {
  double best = 1e30;
  for (int run = 0; run < 3; ++run) {
    timespec start, end;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &start);
    work();
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &end);
    best = std::min(best,
                    double(end.tv_sec - start.tv_sec) + 1e-9 * double(end.tv_nsec - start.tv_nsec));
  }
  return best;
}

// How a loader's processor time grows with its input (issue 21: input x10 -> CPU <= x15). A
// linear loader takes about ten times as long on ten times the input, a quadratic one a hundred.
struct Scaling {
  size_t n = 0;              // the smaller input's size, in the maker's units
  double small_seconds = 0;  // the least of three runs on make(n)
  double large_seconds = 0;  // ... on make(10 n)
  double ratio() const { return large_seconds / small_seconds; }
};

// Grows n until load(make(n)) takes at least 0.2 s of CPU (so that neither the clock nor a fixed
// cost can hide the growth), then times make(10 n). The inputs are made outside the timing. The
// steps are at most x4, so that the smaller input is not far over 0.2 s (nor the larger one's
// memory far over what it needs). Where a format's own bound caps the input (JPEG's 65535
// rows), n stops at largest_n and expect_linear says if 0.2 s was not reached.
constexpr double kSmallestSeconds = 0.2;

// Freed memory stays in the heap instead of going back to the system, so that the second and
// third runs of a size reuse pages the first faulted in. Faulting in fresh pages is half the
// CPU time of a large load here and grows faster than the input on this virtual machine (the
// host backs new guest memory too); it is the kernel's cost, not the loader's algorithm.
inline void keep_freed_memory() {
#ifdef M_MMAP_MAX
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);  // as size_t: never
#endif
}

// Timing under a sanitizer measures its allocator and shadow memory: the scaling tests skip
// there (tests/allowed_skips.txt), where the loaders' inputs are the fuzzers' business.
#define FACET_SKIP_SCALING_UNDER_SANITIZERS() \
  if (::facet::test::kSanitizerBuild)         \
  GTEST_SKIP() << "CPU-time scaling is not measured under sanitizers"

template <typename Make, typename Load>
Scaling measure_scaling(size_t n, Make make, Load load, size_t largest_n = SIZE_MAX) {
  keep_freed_memory();
  for (;;) {
    const auto small = make(n);
    const double seconds = cpu_seconds([&] { load(small); });
    if (seconds >= kSmallestSeconds || n == largest_n) {
      const auto large = make(10 * n);
      return {n, seconds, cpu_seconds([&] { load(large); })};
    }
    const double aim = seconds > 0.01 ? 1.2 * kSmallestSeconds / seconds : 4.0;
    n = std::min(largest_n, size_t(double(n) * std::min(aim, 4.0)) + 1);
  }
}

inline void expect_linear(const Scaling& scaling, const char* what) {
  EXPECT_GE(scaling.small_seconds, kSmallestSeconds) << what << ": the format's bound came first";
  EXPECT_LE(scaling.ratio(), 15.0)
      << what << ": " << scaling.small_seconds << " s of CPU at n = " << scaling.n << ", "
      << scaling.large_seconds << " s at 10 n";
  std::printf("[ scaling  ] %s: n %zu %.3f s, 10n %.3f s, x%.2f\n", what, scaling.n,
              scaling.small_seconds, scaling.large_seconds, scaling.ratio());
}

// The absolute bounds (100k usemtl names, 200k objects, 500k JSON keys: each under 2 s
// of CPU), checked in release builds only: a sanitizer's allocator is what it would time.
inline void expect_under_two_seconds(double seconds, const char* what) {
  if (!kSanitizerBuild) {
    EXPECT_LT(seconds, 2.0) << what;
  }
  std::printf("[ cpu time ] %s: %.3f s\n", what, seconds);
}

}  // namespace facet::test
