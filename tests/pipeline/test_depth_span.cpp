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
  std::uniform_int_distribution<int> offset(-4000000, 4000000);
  std::uniform_int_distribution<uint32_t> mask(0, 255);
  std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    for (int trial = 0; trial < 2000; ++trial) {
      const float z_row = unit(rng), dz_dx = (unit(rng) - 0.5f) * 1e-5f, extra = unit(rng) * 1e-3f;
      const int32_t first = offset(rng);
      // One block row of 8 pixels; a quarter of the trials cover all of it.
      const uint32_t covered = trial % 4 == 0 ? 255u : mask(rng);
      std::vector<float> depths(8), expected_depths(8);
      std::vector<uint32_t> ids(8, 7), expected_ids(8, 7);
      for (int j = 0; j < 8; ++j) depths[j] = expected_depths[j] = unit(rng);
      std::vector<float> min_depths = depths, expected_min = depths;
      for (int j = 0; j < 8; ++j) {
        if (!(covered & (1u << j))) continue;  // left exactly as it was
        const float z = (z_row + dz_dx * float(first + 256 * j)) + extra;
        if (z < expected_depths[j]) {
          expected_depths[j] = z;
          expected_ids[j] = 42;
        }
        if (z < expected_min[j]) expected_min[j] = z;
      }
      depth_test_span(z_row, dz_dx, first, extra, covered, depths.data(), ids.data(), 42);
      depth_min_span(z_row, dz_dx, first, extra, covered, min_depths.data());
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
