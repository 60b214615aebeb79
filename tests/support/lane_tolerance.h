// How far a lane-wise function (the *-inl.h siblings) may be from the scalar original it stands
// in for: the shade stage's stated tolerance, 1e-4, relative above 1 and absolute below.
#pragma once

#include <algorithm>
#include <cmath>

namespace facet::test {

constexpr double kLaneTolerance = 1e-4;

inline double lane_error(double lanes, double scalar) {
  if (std::isnan(lanes) && std::isnan(scalar)) return 0.0;
  return std::abs(lanes - scalar) / std::max(1.0, std::abs(scalar));
}

}  // namespace facet::test
