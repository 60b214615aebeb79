// The CUDA raster kernel (src/cuda/cuda_renderer.cu) evaluates coverage and depth per pixel with
// raster.h's FACET_HD functions (sample_coverage, depth_row, depth_in_row, sample_depth_offset)
// where the CPU walk steps edge values across 8×8 blocks and tests whole spans with SIMD. These
// tests run the kernel's per-pixel loop on the CPU — each pixel visiting its tile's bin in order,
// depth test LESS — and require the CPU raster stage's visibility buffer bit for bit, so the two
// backends start shading from the same samples.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "pipeline/raster.h"
#include "screen_scene.h"

namespace facet::test {
namespace {

// The raster kernel's loop for one pixel, as the GPU runs it (without the shared-memory batching,
// which changes no order).
void device_pixel(const std::vector<TriangleSetup>& setups, const std::vector<uint32_t>& bin,
                  const SamplePattern& pattern, int x, int y, float* depth, uint32_t* ids) {
  for (int s = 0; s < pattern.count; ++s) {
    depth[s] = 1.0f;
    ids[s] = kNoTriangle;
  }
  for (uint32_t id : bin) {
    const TriangleSetup& t = setups[id];
    if (x < t.min_x || x > t.max_x || y < t.min_y || y > t.max_y) continue;
    const unsigned mask = sample_coverage(t, x, y, pattern);
    if (!mask) continue;
    const float z = depth_in_row(t, depth_row(t, y), x);
    for (int s = 0; s < pattern.count; ++s) {
      if (!(mask & (1u << s))) continue;
      const float zs = z + sample_depth_offset(t, pattern, s);
      if (zs < depth[s]) {
        depth[s] = zs;
        ids[s] = id;
      }
    }
  }
}

void expect_same_visibility(int samples, unsigned seed) {
  constexpr int kSize = 192;  // 3×3 tiles
  TestScene scene(kSize, kSize, samples);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-20.0, kSize + 20.0), depth(-0.9, 0.9),
      small(-6.0, 6.0);
  for (int i = 0; i < 600; ++i) {
    // Large, small and sliver triangles, overlapping at random depths, some off the image.
    glm::dvec2 a(pos(rng), pos(rng));
    glm::dvec2 b =
        i % 3 == 0 ? a + glm::dvec2(small(rng), small(rng)) : glm::dvec2(pos(rng), pos(rng));
    glm::dvec2 c = i % 5 == 0 ? (a + b) * 0.5 + glm::dvec2(small(rng) * 0.05, small(rng) * 0.05)
                              : glm::dvec2(pos(rng), pos(rng));
    const double z = depth(rng);
    const uint32_t ia = scene.vertex(a.x, a.y, z);
    const uint32_t ib = scene.vertex(b.x, b.y, z + 0.05 * small(rng));
    const uint32_t ic = scene.vertex(c.x, c.y, z + 0.05 * small(rng));
    scene.triangle(ia, ib, ic);
  }
  std::vector<TriangleAttributes> attributes;
  const std::vector<TriangleSetup> setups = scene.setup(&attributes);
  ASSERT_GT(setups.size(), 400u);
  TileBins bins;
  run_bin(setups, scene.view, 1, bins);
  // The CPU raster's tiles, one after another.
  const int tiles = bins.tiles_x * bins.tiles_y;
  std::vector<uint32_t> cpu_ids(size_t(tiles) * kTilePixels * samples);
  std::vector<float> cpu_depth(cpu_ids.size());
  const ShadingData no_alpha{};  // no triangle is alpha-tested
  auto cpu_tile = [&](int tile) {
    const size_t at = size_t(tile) * kTilePixels * samples;
    return facet::tile_samples(tile, bins.tiles_x, samples, &cpu_ids[at], &cpu_depth[at]);
  };
  for (int tile = 0; tile < tiles; ++tile)
    run_raster_tile(tile, bins, setups, no_alpha, kSize, kSize, cpu_tile(tile));

  const SamplePattern pattern = sample_pattern(samples);
  size_t covered = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const int tile = (y / kTileSize) * bins.tiles_x + x / kTileSize;
      float depth[8];
      uint32_t ids[8];
      device_pixel(setups, bins.triangles[tile], pattern, x, y, depth, ids);
      const TileSamples cpu = cpu_tile(tile);
      for (int s = 0; s < samples; ++s) {
        const size_t i = cpu.pixel(x, y) * samples + s;
        ASSERT_EQ(ids[s], cpu.ids[i]) << "pixel " << x << "," << y << " sample " << s;
        ASSERT_EQ(std::memcmp(&depth[s], &cpu.depth[i], sizeof(float)), 0)
            << "pixel " << x << "," << y << " sample " << s << ": " << depth[s] << " vs "
            << cpu.depth[i];
        covered += ids[s] != kNoTriangle;
      }
    }
  EXPECT_GT(covered, size_t(kSize) * kSize * samples / 2);  // the test judged real coverage
}

TEST(DeviceRaster, PerPixelLoopMatchesTheCpuWalkOneSample) {
  expect_same_visibility(1, 11);
}
TEST(DeviceRaster, PerPixelLoopMatchesTheCpuWalkMsaa4) {
  expect_same_visibility(4, 12);
}
TEST(DeviceRaster, PerPixelLoopMatchesTheCpuWalkMsaa8) {
  expect_same_visibility(8, 13);
}

}  // namespace
}  // namespace facet::test
