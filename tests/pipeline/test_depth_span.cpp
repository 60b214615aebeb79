// The SIMD depth-span kernels against the scalar expression they must reproduce bit for bit
// (depth_span.h), on every SIMD target compiled in and usable on this machine.
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <random>

#include "pipeline/depth_span.h"

namespace facet {
namespace {

TEST(DepthSpan, EveryTargetMatchesTheScalarPath) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<int> offset(-4000000, 4000000), length(1, 70);
  std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    for (int trial = 0; trial < 2000; ++trial) {
      const float z_row = unit(rng), dz_dx = (unit(rng) - 0.5f) * 1e-5f, extra = unit(rng) * 1e-3f;
      const int32_t first = offset(rng);
      const int count = length(rng);
      std::vector<float> depths(count), expected_depths(count);
      std::vector<uint32_t> ids(count, 7), expected_ids(count, 7);
      for (int j = 0; j < count; ++j) depths[j] = expected_depths[j] = unit(rng);
      std::vector<float> min_depths = depths, expected_min = depths;
      for (int j = 0; j < count; ++j) {
        const float z = (z_row + dz_dx * float(first + 256 * j)) + extra;
        if (z < expected_depths[j]) {
          expected_depths[j] = z;
          expected_ids[j] = 42;
        }
        if (z < expected_min[j]) expected_min[j] = z;
      }
      depth_test_span(z_row, dz_dx, first, extra, count, depths.data(), ids.data(), 42);
      depth_min_span(z_row, dz_dx, first, extra, count, min_depths.data());
      ASSERT_EQ(depths, expected_depths) << hwy::TargetName(target) << " trial " << trial;
      ASSERT_EQ(ids, expected_ids) << hwy::TargetName(target) << " trial " << trial;
      ASSERT_EQ(min_depths, expected_min) << hwy::TargetName(target) << " trial " << trial;
    }
    std::printf("depth spans on %s: bit-identical to scalar\n", hwy::TargetName(target));
  }
  hwy::SetSupportedTargetsForTest(0);  // back to the real CPU
}

}  // namespace
}  // namespace facet
