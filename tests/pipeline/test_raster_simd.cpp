// The SIMD block kernels against the scalar coverage and depth expressions they must reproduce
// bit for bit (raster_simd.h), on every SIMD target compiled in and usable on this machine.
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <random>

#include "pipeline/raster_simd.h"

namespace facet {
namespace {

TEST(DepthBlock, EveryTargetMatchesTheScalarPath) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<int> offset(-4000000, 4000000);
  std::uniform_int_distribution<uint32_t> mask(1, 255);
  std::uniform_int_distribution<int> rows(1, 8);
  // Edge steps up to 2^30 subpixels per pixel, as a clipped triangle can have (frame_data.h);
  // edge values around zero, so that rows are cut anywhere.
  std::uniform_int_distribution<int64_t> step(-(int64_t(1) << 30), int64_t(1) << 30);
  std::uniform_int_distribution<int64_t> edge(-(int64_t(1) << 33), int64_t(1) << 33);
  constexpr size_t kStride = 16;  // rows of the test's tile: a block and as much again
  std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    int covered_pixels = 0, cut_pixels = 0;  // both kinds must occur for the test to mean much
    for (int trial = 0; trial < 4000; ++trial) {
      DepthBlock b;
      const int scale = trial % 3;  // steps of all sizes: small ones leave most pixels covered
      for (int k = 0; k < 3; ++k) {
        b.edge[k] = edge(rng) >> (10 * scale);
        b.step_x[k] = step(rng) >> (10 * scale);
        b.step_y[k] = step(rng) >> (10 * scale);
      }
      b.columns = trial % 4 == 0 ? 255u : mask(rng);
      b.rows = rows(rng);
      b.inside = trial % 5 == 0;  // then every column is taken as covered
      for (float& z : b.z_row) z = unit(rng);
      b.dz_dx = (unit(rng) - 0.5f) * 1e-5f;
      b.depth_offset = unit(rng) * 1e-3f;
      b.first_offset = offset(rng);

      std::vector<float> depths(8 * kStride), expected_depths(8 * kStride);
      std::vector<uint32_t> ids(8 * kStride, 7), expected_ids(8 * kStride, 7);
      for (size_t i = 0; i < depths.size(); ++i) depths[i] = expected_depths[i] = unit(rng);
      std::vector<float> min_depths = depths, expected_min = depths;
      for (int r = 0; r < b.rows; ++r) {
        for (int j = 0; j < 8; ++j) {
          if (!(b.columns & (1u << j))) continue;  // left exactly as it was
          bool covered = b.inside;
          if (!covered) {
            covered = true;
            for (int k = 0; k < 3; ++k)
              covered = covered && b.edge[k] + b.step_x[k] * j + b.step_y[k] * r >= 0;
          }
          cut_pixels += !covered;
          if (!covered) continue;
          ++covered_pixels;
          const float z = (b.z_row[r] + b.dz_dx * float(b.first_offset + 256 * j)) + b.depth_offset;
          const size_t i = r * kStride + j;
          if (z < expected_depths[i]) {
            expected_depths[i] = z;
            expected_ids[i] = 42;
          }
          if (z < expected_min[i]) expected_min[i] = z;
        }
      }
      depth_test_block(b, depths.data(), ids.data(), kStride, 42);
      depth_min_block(b, min_depths.data(), kStride);
      ASSERT_EQ(depths, expected_depths) << hwy::TargetName(target) << " trial " << trial;
      ASSERT_EQ(ids, expected_ids) << hwy::TargetName(target) << " trial " << trial;
      ASSERT_EQ(min_depths, expected_min) << hwy::TargetName(target) << " trial " << trial;
    }
    EXPECT_GT(covered_pixels, 10000);
    EXPECT_GT(cut_pixels, 10000);
    std::printf("depth blocks on %s: bit-identical to scalar\n", hwy::TargetName(target));
  }
  hwy::SetSupportedTargetsForTest(0);  // back to the real CPU
}

// The row kernel against the exact int64 test of each sample, with edge values far beyond 32 bits
// (clamped by the kernel) and steps up to its limit, for one sample (whole rows and narrow ones)
// and the MSAA patterns (narrow), on every target.
TEST(DepthRows, EveryTargetMatchesTheScalarPath) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<int64_t> step_y(-(int64_t(1) << 38), int64_t(1) << 38);
  std::uniform_int_distribution<int64_t> edge(-(int64_t(1) << 40), int64_t(1) << 40);
  std::uniform_int_distribution<int32_t> coefficient(-(1 << 22), 1 << 22);
  std::uniform_int_distribution<int> offset(-200000, 200000);
  constexpr int kSampleCounts[] = {1, 2, 4, 8};
  std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    int covered_samples = 0, cut_samples = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      DepthRows b;
      b.samples = kSampleCounts[trial % 4];
      const SamplePattern pattern = sample_pattern(b.samples);
      b.narrow = b.samples > 1 || trial % 8 == 1;  // then only the first kNarrowColumns are taken
      const int columns = b.narrow ? kNarrowColumns : kRowSpanColumns;
      const int scale = trial / 4 % 4;  // from steps at the limit to steps of a few pixels
      for (int k = 0; k < 3; ++k) {
        b.edge[k] = edge(rng) >> (7 * scale + 6);
        b.step_y[k] = step_y(rng) >> (7 * scale + 6);
        b.a[k] = coefficient(rng) >> (4 * scale);
        b.b[k] = coefficient(rng) >> (4 * scale);
        // The largest step row_span_fits allows with these sample offsets, and anything below.
        int32_t limit = int32_t(kRowSpanLimit / (columns - 1));
        while (limit > 0 && !row_span_fits(limit, b.a[k], b.b[k], columns, pattern))
          limit -= limit / 64 + 1;
        b.step_x[k] = std::uniform_int_distribution<int32_t>(-limit, limit)(rng) >> (4 * scale);
        ASSERT_TRUE(row_span_fits(b.step_x[k], b.a[k], b.b[k], columns, pattern));
      }
      b.columns = trial % 5 == 0 ? ~uint64_t(0) : rng() & rng();
      if (b.narrow) b.columns &= (uint64_t(1) << kNarrowColumns) - 1;
      b.rows = 1 + int(rng() % kRowSpanColumns);
      b.z_ref = unit(rng);
      b.dz_dy = (unit(rng) - 0.5f) * 1e-5f;
      b.dz_dx = (unit(rng) - 0.5f) * 1e-5f;
      b.y_offset = offset(rng);
      b.x_offset = offset(rng);

      const size_t stride = size_t(kRowSpanColumns) * b.samples;
      std::vector<float> depths(b.rows * stride);
      for (float& d : depths) d = unit(rng);
      std::vector<float> expected_depths = depths, min_depths = depths, expected_min = depths;
      std::vector<uint32_t> ids(depths.size(), 7), expected_ids = ids;
      for (int r = 0; r < b.rows; ++r) {
        const float z_row = b.z_ref + b.dz_dy * float(b.y_offset + int64_t(256) * r);
        for (int j = 0; j < kRowSpanColumns; ++j) {
          if (!(b.columns >> j & 1)) continue;
          for (int s = 0; s < b.samples; ++s) {
            const int64_t ox = pattern.offset[s][0] * kSampleUnit;
            const int64_t oy = pattern.offset[s][1] * kSampleUnit;
            bool covered = true;
            for (int k = 0; k < 3; ++k)
              covered = covered && b.edge[k] + int64_t(b.step_x[k]) * j + b.step_y[k] * r +
                                           b.a[k] * ox + b.b[k] * oy >=
                                       0;
            cut_samples += !covered;
            if (!covered) continue;
            ++covered_samples;
            const float sample_offset = b.dz_dx * float(ox) + b.dz_dy * float(oy);
            const float z = (z_row + b.dz_dx * float(b.x_offset + 256 * j)) + sample_offset;
            const size_t i = r * stride + j * b.samples + s;
            if (z < expected_depths[i]) {
              expected_depths[i] = z;
              expected_ids[i] = 42;
            }
            if (z < expected_min[i]) expected_min[i] = z;
          }
        }
      }
      depth_test_rows(b, depths.data(), ids.data(), stride, 42);
      depth_min_rows(b, min_depths.data(), stride);
      ASSERT_EQ(depths, expected_depths)
          << hwy::TargetName(target) << " trial " << trial << " samples " << b.samples;
      ASSERT_EQ(ids, expected_ids) << hwy::TargetName(target) << " trial " << trial;
      ASSERT_EQ(min_depths, expected_min) << hwy::TargetName(target) << " trial " << trial;
    }
    EXPECT_GT(covered_samples, 100000);
    EXPECT_GT(cut_samples, 100000);
    std::printf("depth rows on %s: bit-identical to scalar\n", hwy::TargetName(target));
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace
}  // namespace facet
