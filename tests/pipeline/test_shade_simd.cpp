// The shade stage's SIMD path (shade_simd.h) against the scalar shade_visible_pixel it stands in
// for, pixel by pixel on whole frames: the real stages rasterize each tile, run_shade_tile shades
// it (taking the SIMD path wherever simd_shades allows), and every covered pixel is shaded again
// by the scalar reference, with one sample per pixel and with MSAA. They differ only by float
// against double barycentrics, so nearly every pixel agrees to 1e-4; a shadow tap whose stored
// depth lies within those last bits of the lookup's may flip, which 1 pixel in 1000 is allowed.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "pipeline/frame.h"
#include "pipeline/shade_simd.h"
#include "pipeline/stages.h"
#include "scene/scene_loader.h"
#include "support/test_support.h"

namespace facet {
namespace {

struct Comparison {
  int compared = 0;      // covered pixels
  int simd = 0;          // of which the material takes the SIMD path
  int outliers = 0;      // pixels off by more than the tolerance
  double max_error = 0;  // over the others
};

Comparison compare_paths(const SceneData& scene, RenderOptions options, int msaa = 1) {
  options.msaa = msaa;
  options.ssaa = 1;
  const FrameView view = camera_view(scene.camera, options);
  const FrameLighting lighting{scene.lights, scene.ambient};
  ShadowWork work;
  ShadowMapSet maps;
  ShadowSource shadows;
  if (options.shadows == ShadowMode::kMap && !scene.lights.empty()) {
    std::vector<ShadowMap> planned;
    plan_shadow_maps(scene, lighting.lights, options.shadow_map_size, planned);
    run_shadow_maps(scene, planned, options, 1, work, maps);
    shadows.mode = ShadowMode::kMap;
    shadows.maps = maps.views.data();
  }
  std::vector<TextureView> views;
  make_texture_views(scene.textures, views);
  GeometryPass pass;
  run_geometry_pass(scene, lighting, view, views, options.filter, options.anisotropy, 1, pass);
  const std::vector<TriangleSetup>& triangles = pass.triangles;
  const TileBins& bins = pass.bins;
  const ShadingData& shading = pass.shading;
  const glm::vec3 background(0.1f, 0.2f, 0.3f);
  const ShadeInputs inputs{shading, &triangles, background, shadows};
  auto visibility = [&shadows](int light, glm::vec3 p, glm::vec3 n) {
    return cpu_shadow_visibility(shadows, light, p, n);
  };
  std::vector<uint32_t> ids(kTilePixels * msaa);
  std::vector<float> depth(kTilePixels * msaa);
  std::vector<glm::vec3> linear(kTilePixels);
  Comparison result;
  for (int tile = 0; tile < bins.tiles_x * bins.tiles_y; ++tile) {
    const TileSamples samples = tile_samples(tile, bins.tiles_x, msaa, ids.data(), depth.data());
    run_raster_tile(tile, bins, triangles, shading, view.width, view.height, samples);
    run_shade_tile(inputs, view.width, view.height, samples, linear.data());
    for (int y = samples.y0; y < std::min(samples.y0 + kTileSize, view.height); ++y)
      for (int x = samples.x0; x < std::min(samples.x0 + kTileSize, view.width); ++x) {
        const size_t p = samples.pixel(x, y);
        const uint32_t* pixel_ids = &ids[p * msaa];
        const glm::vec3 expected = shade_visible_pixel(shading, triangles.data(), pixel_ids, msaa,
                                                       x, y, background, visibility);
        const uint32_t seen = *std::min_element(pixel_ids, pixel_ids + msaa);  // kNoTriangle: none
        if (seen == kNoTriangle) {
          EXPECT_EQ(linear[p], expected);
          continue;
        }
        ++result.compared;
        const Material& m = scene.materials[pass.attributes[seen].material];
        result.simd += simd_shades(shading, m);
        double error = 0;
        for (int c = 0; c < 3; ++c)
          error = std::max(error, std::abs(double(linear[p][c]) - double(expected[c])) /
                                      std::max(1.0, std::abs(double(expected[c]))));
        if (error > 1e-4)
          ++result.outliers;
        else
          result.max_error = std::max(result.max_error, error);
      }
  }
  return result;
}

// An uncompressed 24-bit TGA of w × h texels: a colour ramp with a checker on it, so that
// neighbouring texels differ and a wrong texel or weight shows.
void write_texture(const std::string& path, int w, int h) {
  std::ofstream out(path, std::ios::binary);
  const unsigned char header[18] = {0,
                                    0,
                                    2,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    0,
                                    (unsigned char)(w & 255),
                                    (unsigned char)(w >> 8),
                                    (unsigned char)(h & 255),
                                    (unsigned char)(h >> 8),
                                    24,
                                    0};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool check = ((x / 5) + (y / 3)) % 2 == 0;
      const unsigned char bgr[3] = {(unsigned char)(check ? 40 : 220), (unsigned char)(y * 255 / h),
                                    (unsigned char)(x * 255 / w)};
      out.write(reinterpret_cast<const char*>(bgr), 3);
    }
}

void expect_agreement(const Comparison& c, int min_pixels) {
  EXPECT_GE(c.simd, min_pixels);
  EXPECT_LE(c.outliers, c.compared / 1000) << c.compared << " pixels";
  EXPECT_LE(c.max_error, 1e-4);
  std::printf("%d covered pixels, %d through SIMD, %d outliers, max error %.2g\n", c.compared,
              c.simd, c.outliers, c.max_error);
}

// Every light type (point, smooth and hard-edged spot, directional) with shadow maps, back faces
// (cull none), a specular and a matte material, a diffuse map from a file under every filter the
// SIMD path takes (nearest, bilinear, trilinear: the map is minified, λ about 1 to 3), with one
// sample and with MSAA.
TEST(ShadeSimd, AgreesWithTheScalarPathForEveryLightType) {
  const std::string dir = test::scratch_dir("shade_simd");
  write_texture(dir + "/ramp.tga", 613, 389);  // not powers of two: the wrap divides
  std::ofstream(dir + "/scene.json") << R"({
    "camera": {"position": [3, 5, 7], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov_y": 50},
    "image": {"width": 256, "height": 192},
    "render": {"shadows": "map", "shadow_map_size": 512, "cull": "none"},
    "ambient": [0.05, 0.05, 0.05],
    "lights": [
      {"type": "point", "position": [2, 4, 1], "power": 600},
      {"type": "spot", "position": [-2, 5, 2], "direction": [0.3, -1, -0.2], "power": 900,
       "inner_angle": 20, "outer_angle": 35},
      {"type": "spot", "position": [0, 6, -3], "direction": [0, -1, 0.5], "power": 700,
       "inner_angle": 30, "outer_angle": 30},
      {"type": "directional", "direction": [-0.4, -1, -0.3], "irradiance": 1.5}],
    "objects": [
      {"primitive": "plane", "size": [12, 12],
       "material": {"kd": [0.8, 0.8, 0.8], "ks": [0.3, 0.3, 0.3], "ns": 40, "map_kd": "ramp.tga"}},
      {"primitive": "sphere", "translate": [0, 1, 0], "scale": 0.9,
       "material": {"kd": [0.7, 0.3, 0.2], "ks": [0.5, 0.5, 0.5], "ns": 80}},
      {"primitive": "cube", "translate": [-1.8, 0.5, 0.8], "rotate": [0, 30, 0],
       "material": {"kd": [0.2, 0.6, 0.3]}},
      {"primitive": "plane", "size": [1.5, 1.5], "translate": [1.5, 1.2, -1], "rotate": [70, 0, 0],
       "material": {"kd": [0.9, 0.9, 0.2], "ks": [0.2, 0.2, 0.2], "ns": 10}}]})";
  std::unique_ptr<SceneData> scene = load_scene_file(dir + "/scene.json", LoadOptions{});
  for (TextureFilter filter :
       {TextureFilter::kBilinear, TextureFilter::kNearest, TextureFilter::kTrilinear}) {
    RenderOptions options = scene->options;
    options.filter = filter;
    expect_agreement(compare_paths(*scene, options), 20000);
    options.shadows = ShadowMode::kOff;
    expect_agreement(compare_paths(*scene, options), 20000);
  }
  // MSAA: each distinct triangle of a pixel shaded once at its centre, the pixel their average.
  RenderOptions options = scene->options;
  for (TextureFilter filter : {TextureFilter::kBilinear, TextureFilter::kTrilinear}) {
    options.filter = filter;
    for (int msaa : {2, 4, 8}) expect_agreement(compare_paths(*scene, options, msaa), 20000);
  }
}

// The seed's own scene: a real textured model and floor under a point light's cube map.
TEST(ShadeSimd, AgreesWithTheScalarPathOnTheSeedScene) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  std::unique_ptr<SceneData> scene =
      load_scene_file(test::shared_path("scenes/seed.json"), LoadOptions{});
  expect_agreement(compare_paths(*scene, scene->options), 50000);
  expect_agreement(compare_paths(*scene, scene->options, 4), 50000);
  RenderOptions trilinear = scene->options;
  trilinear.filter = TextureFilter::kTrilinear;
  expect_agreement(compare_paths(*scene, trilinear, 4), 50000);
}

}  // namespace
}  // namespace facet
