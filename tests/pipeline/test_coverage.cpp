// Exactness of coverage against hand-computed answers (SPEC §4): the top-left rule, watertight
// shared edges, near-plane clipping and the guard band. Triangles are given in screen pixels
// and run through the real setup stage and the real coverage walk; hits are counted per sample.
#include <gtest/gtest.h>

#include <random>

#include "pipeline/screen_scene.h"

namespace facet {
namespace {

using test::Coverage;
using test::TestScene;
constexpr int kSize = test::kScreenSize;

// Counter-clockwise on screen-with-y-up is front; on our y-down pixel grid that is clockwise.
TEST(Coverage, TopLeftRuleRectangleThroughPixelCentres) {
  for (bool reverse : {false, true}) {
    TestScene scene;
    uint32_t a = scene.vertex(2.5, 2.5), b = scene.vertex(6.5, 2.5), c = scene.vertex(6.5, 5.5),
             d = scene.vertex(2.5, 5.5);
    if (reverse) {
      scene.triangle(a, c, b);
      scene.triangle(a, d, c);
    } else {
      scene.triangle(a, b, c);
      scene.triangle(a, c, d);
    }
    Coverage coverage = scene.rasterize();
    // Left edge x = 2.5 and top edge y = 2.5 are in; right x = 6.5 and bottom y = 5.5 are out.
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        EXPECT_EQ(coverage.at(x, y), (x >= 2 && x <= 5 && y >= 2 && y <= 4) ? 1 : 0)
            << "pixel " << x << "," << y << (reverse ? " (reversed winding)" : "");
  }
}

TEST(Coverage, TopLeftRuleTriangles) {
  // Top edge y = 1.5 and left edge x = 1.5 in, hypotenuse (a bottom-right edge) out:
  // pixels with i + j < 4 for offsets i, j ≥ 0 from (1, 1): 4 + 3 + 2 + 1 = 10.
  {
    TestScene scene;
    scene.triangle({1.5, 1.5}, {5.5, 1.5}, {1.5, 5.5});
    Coverage coverage = scene.rasterize();
    int total = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        bool expected = x >= 1 && y >= 1 && (x - 1) + (y - 1) < 4;
        EXPECT_EQ(coverage.at(x, y), expected ? 1 : 0) << x << "," << y;
        total += coverage.at(x, y);
      }
    EXPECT_EQ(total, 10);
  }
  // The mirror image: bottom edge y = 5.5 and right edge x = 5.5 out, the hypotenuse (now a
  // top-left edge) in: offsets i, j ≥ 1 from (5.5, 5.5) with i + j ≤ 4: 6 pixels.
  {
    TestScene scene;
    scene.triangle({5.5, 5.5}, {1.5, 5.5}, {5.5, 1.5});
    Coverage coverage = scene.rasterize();
    int total = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        int i = 5 - x, j = 5 - y;  // centre offsets from 5.5, in whole pixels
        bool expected = i >= 1 && j >= 1 && i + j <= 4;
        EXPECT_EQ(coverage.at(x, y), expected ? 1 : 0) << x << "," << y;
        total += coverage.at(x, y);
      }
    EXPECT_EQ(total, 6);
  }
}

TEST(Coverage, CullModesKeepOneWinding) {
  // Clockwise on the y-down grid = counter-clockwise in NDC = front.
  auto count = [](CullMode cull, bool front) {
    TestScene scene(kSize, kSize, 1, cull);
    uint32_t a = scene.vertex(4, 4), b = scene.vertex(40, 4), c = scene.vertex(4, 40);
    front ? scene.triangle(a, c, b) : scene.triangle(a, b, c);
    Coverage coverage = scene.rasterize();
    int total = 0;
    for (int h : coverage.hits) total += h;
    return total;
  };
  EXPECT_GT(count(CullMode::kBack, true), 0);
  EXPECT_EQ(count(CullMode::kBack, false), 0);
  EXPECT_EQ(count(CullMode::kFront, true), 0);
  EXPECT_GT(count(CullMode::kFront, false), 0);
  EXPECT_EQ(count(CullMode::kNone, true), count(CullMode::kNone, false));
}

// (a) A square tiled by random triangles that share edges: every sample inside is hit exactly
// once and none outside, at 1 and 4 samples per pixel.
TEST(Coverage, RandomTilingIsWatertight) {
  for (int samples : {1, 4}) {
    TestScene scene(256, 256, samples);
    std::mt19937 rng(1234);
    // Small enough that every cell stays a convex quad, so no triangle folds over.
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    constexpr int kCells = 24;  // 24×24 cells × 2 = 1152 triangles
    const double origin = 16.0, cell = 224.0 / kCells;
    std::vector<uint32_t> grid;
    for (int j = 0; j <= kCells; ++j)
      for (int i = 0; i <= kCells; ++i) {
        // Interior vertices jitter freely; boundary ones only along the boundary.
        double x = origin + i * cell, y = origin + j * cell;
        if (i > 0 && i < kCells) x += jitter(rng) * cell;
        if (j > 0 && j < kCells) y += jitter(rng) * cell;
        grid.push_back(scene.vertex(x, y, jitter(rng), 0.5 + (jitter(rng) + 0.2) * 8.0));
      }
    std::bernoulli_distribution flip(0.5);
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) {
        uint32_t v00 = grid[j * (kCells + 1) + i], v10 = v00 + 1, v01 = v00 + kCells + 1,
                 v11 = v01 + 1;
        if (flip(rng)) {
          scene.triangle(v00, v10, v11);
          scene.triangle(v00, v11, v01);
        } else {
          scene.triangle(v00, v10, v01);
          scene.triangle(v10, v11, v01);
        }
      }
    ASSERT_GE(scene.triangles.size(), 1000u);
    Coverage coverage = scene.rasterize();
    const SamplePattern& pattern = sample_pattern(samples);
    int errors = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x)
        for (int s = 0; s < samples; ++s) {
          // The square's boundary lies on pixel edges (16 and 240), never through a sample.
          double sx = x + 0.5 + pattern.offset[s][0] / 16.0,
                 sy = y + 0.5 + pattern.offset[s][1] / 16.0;
          int expected = (sx > 16 && sx < 240 && sy > 16 && sy < 240) ? 1 : 0;
          if (coverage.at(x, y, s) != expected && ++errors < 10)
            ADD_FAILURE() << "sample " << x << "," << y << "/" << s << " hit "
                          << coverage.at(x, y, s) << " times, expected " << expected;
        }
    EXPECT_EQ(errors, 0) << samples << " samples per pixel";
  }
}

// (c) A floor crossing the near plane: camera at height 0.5 looking along -Z, near = 1, fov 90°.
// The floor (y = -0.5) is visible from the horizon down to where it meets the near plane,
// y_ndc = -0.5/1 = -0.5, i.e. image rows [32, 48) of 64; nothing below (cut off) or above.
TEST(Coverage, NearPlaneCutsTriangle) {
  TestScene scene;
  const float n = 1.0f, f = 1000.0f;
  // OpenGL perspective with f = cot(45°) = 1, aspect 1: clip = (x, y, A z + B, -z).
  const float A = -(f + n) / (f - n), B = -2.0f * f * n / (f - n);
  auto eye_vertex = [&](float x, float y, float z) {
    scene.clip_vertex({x, y, A * z + B, -z});
    return uint32_t(scene.vertices.clip.size() - 1);
  };
  // A triangle far wider and deeper than the view, reaching behind the camera (z > 0).
  uint32_t a = eye_vertex(-5000, -0.5f, 50), b = eye_vertex(5000, -0.5f, 50),
           c = eye_vertex(0, -0.5f, -900);
  scene.triangle(a, b, c);
  Coverage coverage = scene.rasterize();
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      EXPECT_EQ(coverage.at(x, y), (y >= 32 && y < 48) ? 1 : 0) << x << "," << y;
}

TEST(Coverage, TriangleBehindCameraDrawsNothing) {
  TestScene scene;
  // Behind the eye (w < 0), where a naive divide would mirror it onto the screen.
  scene.clip_vertex({-1, -1, 0.5f, -1});
  scene.clip_vertex({3, -1, 0.5f, -1});
  scene.clip_vertex({-1, 3, 0.5f, -1});
  scene.triangle(0, 1, 2);
  Coverage coverage = scene.rasterize();
  for (int h : coverage.hits) EXPECT_EQ(h, 0);
}

// (e) A huge triangle, 10^7 pixels across, far beyond the guard band: one edge is the vertical
// line x = 10.25 through the image, so exactly columns 0..9 are covered in every row.
TEST(Coverage, HugeTriangleBeyondGuardBand) {
  for (double w : {1.0, 7.0}) {
    TestScene scene;
    scene.triangle({10.25, -1e7}, {10.25, 1e7}, {-1e7, 0}, 0.0, w);
    Coverage coverage = scene.rasterize();
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) EXPECT_EQ(coverage.at(x, y), x <= 9 ? 1 : 0) << x << "," << y;
  }
}

TEST(Coverage, DegenerateTriangleCoversNothing) {
  TestScene scene;
  scene.triangle({1.5, 1.5}, {30.5, 30.5}, {10.5, 10.5});
  Coverage coverage = scene.rasterize();
  for (int h : coverage.hits) EXPECT_EQ(h, 0);
}

TEST(Coverage, NonFiniteVerticesAreDropped) {
  TestScene scene;
  scene.clip_vertex({NAN, 0, 0, 1});
  scene.clip_vertex({1, 0, 0, 1});
  scene.clip_vertex({0, 1, 0, 1});
  scene.triangle(0, 1, 2);
  Coverage coverage = scene.rasterize();
  for (int h : coverage.hits) EXPECT_EQ(h, 0);
}

}  // namespace
}  // namespace facet
