// The lane-wise sibling of interpolate.h (pipeline/interpolate-inl.h) against interpolate_pixel
// and interpolate_vertex, on the demo scene's real triangles: random fragments of each drawn
// tile (a pixel of the tile and a triangle of its bin, in runs of one triangle and alone), on
// every SIMD target compiled in that this CPU runs. The lanes interpolate in float where the
// scalar path uses double: within 1e-4 (relative above 1), the shade stage's stated tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "pipeline/frame_plan.h"
#include "scene/scene_loader.h"
#include "support/lane_tolerance.h"

// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/test_lanes.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "core/lanes-inl.h"
#include "pipeline/interpolate-inl.h"

#ifndef FACET_TEST_PIPELINE_LANES_ONCE
#define FACET_TEST_PIPELINE_LANES_ONCE
namespace facet::lanes_test {

using test::kLaneTolerance;
using test::lane_error;

// The demo scene's image pass at 320 × 180, geometry only.
struct DemoPass {
  std::unique_ptr<SceneData> scene = make_demo_scene(LoadOptions{});
  FrameLighting lighting{scene->lights, scene->ambient};
  std::vector<TextureView> textures;
  FrameView view;
  GeometryPass pass;
  DemoPass() {
    RenderOptions options = scene->options;
    options.width = 320;
    options.height = 180;
    options.msaa = 1;
    view = camera_view(scene->camera, options);
    make_texture_views(scene->textures, textures);
    run_geometry_pass(*scene, lighting, view, textures, TextureFilter::kTrilinear, 1, 1, pass);
  }
};

}  // namespace facet::lanes_test
#endif

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {
namespace {

using namespace lanes_test;

void CheckInterpolation() {
  const DF df;
  const DI di;
  const size_t n = hn::Lanes(df);
  const DemoPass demo;
  const GeometryPass& pass = demo.pass;
  const ShadingData& d = pass.shading;
  const float* world = &d.world[0].x;
  const float* uvs = &d.uv[0].x;
  std::mt19937 rng(9);
  int fragments = 0;
  for (int tile = 0; tile < pass.bins.tiles_x * pass.bins.tiles_y; ++tile) {
    const std::vector<uint32_t>& bin = pass.bins.triangles[tile];
    if (bin.empty()) continue;
    const int x0 = (tile % pass.bins.tiles_x) * kTileSize,
              y0 = (tile / pass.bins.tiles_x) * kTileSize;
    std::uniform_int_distribution<size_t> pick(0, bin.size() - 1);
    std::uniform_int_distribution<int> pixel(0, kTilePixels - 1);
    for (int trial = 0; trial < 50; ++trial) {
      alignas(64) uint32_t ids[kMaxLanes];
      alignas(64) uint16_t pixels[kMaxLanes];
      alignas(64) int32_t pixel_i[kMaxLanes];
      for (size_t lane = 0; lane < n; ++lane) {
        // Runs of lanes on one triangle, as a tile's neighbouring pixels mostly are.
        ids[lane] = lane > 0 && trial % 3 != 0 && pixel(rng) % 2 ? ids[lane - 1] : bin[pick(rng)];
        pixels[lane] = uint16_t(pixel(rng));
        pixel_i[lane] = pixels[lane];
      }
      const VI tile_pixel = hn::Load(di, pixel_i);
      const VF pixel_x = hn::ConvertTo(df, hn::And(tile_pixel, hn::Set(di, kTileSize - 1)));
      const VF pixel_y = hn::ConvertTo(df, hn::ShiftRight<6>(tile_pixel));
      const LaneTriangles lt = lane_triangles(df, d, pass.triangles.data(), ids, pixels, x0, y0);
      const LanePixelBarycentrics pb = interpolate_pixel(df, lt, pixel_x, pixel_y, true);
      const LanePixelBarycentrics plain = interpolate_pixel(df, lt, pixel_x, pixel_y, false);
      alignas(64) float got[9][kMaxLanes], plain_b[3][kMaxLanes], p[3][kMaxLanes], uv[2][kMaxLanes];
      for (int k = 0; k < 3; ++k) {
        hn::Store(pb.b[k], df, got[k]);
        hn::Store(pb.db_dx[k], df, got[3 + k]);
        hn::Store(pb.db_dy[k], df, got[6 + k]);
        hn::Store(plain.b[k], df, plain_b[k]);
      }
      const V3 position = interpolate_vertex(df, world, 3, lt.vertex, pb.b);
      const V3 uv_lanes = interpolate_vertex(df, uvs, 2, lt.vertex, pb.b);
      hn::Store(position.x, df, p[0]);
      hn::Store(position.y, df, p[1]);
      hn::Store(position.z, df, p[2]);
      hn::Store(uv_lanes.x, df, uv[0]);
      hn::Store(uv_lanes.y, df, uv[1]);
      for (size_t lane = 0; lane < n; ++lane, ++fragments) {
        const uint32_t id = ids[lane];
        const TriangleAttributes& attributes = d.attributes[id];
        const int x = x0 + pixels[lane] % kTileSize, y = y0 + pixels[lane] / kTileSize;
        const PixelBarycentrics expected =
            facet::interpolate_pixel(pass.triangles[id], attributes, x, y, true);
        for (int k = 0; k < 3; ++k) {
          ASSERT_LE(lane_error(got[k][lane], expected.b[k]), kLaneTolerance)
              << "b on " << hwy::TargetName(HWY_TARGET) << ", triangle " << id;
          ASSERT_LE(lane_error(got[3 + k][lane], expected.db_dx[k]), kLaneTolerance)
              << "db_dx on " << hwy::TargetName(HWY_TARGET) << ", triangle " << id;
          ASSERT_LE(lane_error(got[6 + k][lane], expected.db_dy[k]), kLaneTolerance)
              << "db_dy on " << hwy::TargetName(HWY_TARGET) << ", triangle " << id;
          ASSERT_EQ(plain_b[k][lane], got[k][lane]) << "b without derivatives";
        }
        // At the lanes' own barycentrics, so that only the interpolation is compared.
        const glm::vec3 b(got[0][lane], got[1][lane], got[2][lane]);
        const glm::vec3 expected_p = facet::interpolate_vertex(d.world, attributes.vertex, b);
        const glm::vec2 expected_uv = facet::interpolate_vertex(d.uv, attributes.vertex, b);
        for (int c = 0; c < 3; ++c)
          ASSERT_LE(lane_error(p[c][lane], expected_p[c]), kLaneTolerance)
              << hwy::TargetName(HWY_TARGET);
        for (int c = 0; c < 2; ++c)
          ASSERT_LE(lane_error(uv[c][lane], expected_uv[c]), kLaneTolerance)
              << hwy::TargetName(HWY_TARGET);
      }
    }
  }
  EXPECT_GE(fragments, 500 * int(n));  // most tiles of the frame are drawn
}

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace facet {
namespace {

HWY_EXPORT(CheckInterpolation);

TEST(Lanes, InterpolationMatchesInterpolatePixelAndVertex) {
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    HWY_DYNAMIC_DISPATCH(CheckInterpolation)();
    std::printf("checked on %s\n", hwy::TargetName(target));
  }
  hwy::SetSupportedTargetsForTest(0);  // back to the real CPU
}

}  // namespace
}  // namespace facet
#endif  // HWY_ONCE
