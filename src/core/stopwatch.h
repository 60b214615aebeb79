// The clock that stage times (FrameStats, SPEC §6) are measured with.
#pragma once

#include <chrono>

namespace facet {

using Clock = std::chrono::steady_clock;

inline double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

}  // namespace facet
