// The bin stage keeps submission order per tile however many threads bin (SPEC §6: per-thread
// bins merged in submission order): 40,000 random triangles — enough for the parallel path —
// binned on 1, 2 and 3 threads give the same bins, each in increasing id order, each holding
// exactly the tiles its bounding box touches.
#include <gtest/gtest.h>

#include <random>

#include "screen_scene.h"

namespace facet::test {
namespace {

TEST(Bin, ParallelBinsEqualSerialBinsInSubmissionOrder) {
  TestScene scene(700, 500);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-30.0, 730.0), y(-30.0, 530.0), d(-40.0, 40.0);
  for (int i = 0; i < 40000; ++i) {
    const glm::dvec2 a(x(rng), y(rng));
    scene.triangle(a, a + glm::dvec2(d(rng), d(rng)), a + glm::dvec2(d(rng), d(rng)));
  }
  const std::vector<TriangleSetup> setups = scene.setup();
  ASSERT_GT(setups.size(), 32768u);  // the parallel path (bin.cpp)
  TileBins serial;
  run_bin(setups, scene.view, 1, serial);
  size_t entries = 0;
  for (size_t tile = 0; tile < serial.triangles.size(); ++tile) {
    const int tx = int(tile) % serial.tiles_x, ty = int(tile) / serial.tiles_x;
    for (size_t k = 0; k < serial.triangles[tile].size(); ++k) {
      const TriangleSetup& t = setups[serial.triangles[tile][k]];
      EXPECT_TRUE(t.min_x / kTileSize <= tx && tx <= t.max_x / kTileSize &&
                  t.min_y / kTileSize <= ty && ty <= t.max_y / kTileSize);
      if (k > 0) {
        EXPECT_LT(serial.triangles[tile][k - 1], serial.triangles[tile][k]);
      }
    }
    entries += serial.triangles[tile].size();
  }
  size_t expected = 0;
  for (const TriangleSetup& t : setups)
    expected += size_t(t.max_x / kTileSize - t.min_x / kTileSize + 1) *
                size_t(t.max_y / kTileSize - t.min_y / kTileSize + 1);
  EXPECT_EQ(entries, expected);
  for (int threads : {2, 3}) {
    TileBins parallel;
    run_bin(setups, scene.view, threads, parallel);
    EXPECT_EQ(parallel.triangles, serial.triangles) << threads << " threads";
  }
}

}  // namespace
}  // namespace facet::test
