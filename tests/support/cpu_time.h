// The processor time of a piece of work, for the loaders' linear-time checks (issue 21): the
// least of three runs, so that a busy machine slows no verdict.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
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

}  // namespace facet::test
