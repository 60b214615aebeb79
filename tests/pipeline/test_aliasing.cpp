// Texture aliasing against ground truth: a checkerboard floor running to the horizon, rendered with
// 32×32 supersampling, is the reference; at one sample per pixel, trilinear filtering must be
// closer to it than bilinear, and 16× anisotropic closer than trilinear (RMSE in linear space),
// each at the RMSE the README quotes, within ±0.002: enough for float rounding between SIMD
// targets, far less than the step to the next filter or a changed LOD bias.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "facet/facet.h"
#include "support/test_support.h"

namespace facet {
namespace {

std::vector<float> render_floor(const std::string& filter, int ssaa) {
  std::string dir = test::scratch_dir("aliasing_" + filter + std::to_string(ssaa));
  std::ofstream(dir + "/scene.json") << R"({
    "camera": {"position": [0, 1, 0], "look_at": [0, 0.55, -4], "fov_y": 50, "near": 0.1, "far": 1000},
    "image": {"width": 128, "height": 64},
    "render": {"filter": ")" + filter + R"(", "ssaa": )" +
                                            std::to_string(ssaa) + R"(},
    "ambient": [1, 1, 1],
    "objects": [{"primitive": "plane", "size": [1000, 1000], "uv_scale": [250, 250],
                 "material": {"kd": [1, 1, 1], "map_kd": "checker"}}]})";
  LoadOptions options;
  options.limits.max_samples_per_pixel = 32 * 32;
  Scene scene = Scene::load(dir + "/scene.json", options);
  scene.options().aovs |= facet::aov_bit(facet::Aov::kLinear);
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);
  return frame.linear;
}

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += double(a[i] - b[i]) * double(a[i] - b[i]);
  return std::sqrt(sum / double(a.size()));
}

TEST(Aliasing, BetterFiltersAreCloserToSupersampledGroundTruth) {
  const std::vector<float> truth = render_floor("bilinear", 32);
  const double bilinear = rmse(render_floor("bilinear", 1), truth);
  const double trilinear = rmse(render_floor("trilinear", 1), truth);
  const double anisotropic = rmse(render_floor("anisotropic", 1), truth);
  std::printf(
      "RMSE against 32x32 SSAA (linear): bilinear %.4f, trilinear %.4f, anisotropic16 %.4f\n",
      bilinear, trilinear, anisotropic);
  RecordProperty("rmse_bilinear", std::to_string(bilinear));
  RecordProperty("rmse_trilinear", std::to_string(trilinear));
  RecordProperty("rmse_anisotropic16", std::to_string(anisotropic));
  EXPECT_LT(trilinear, bilinear);
  EXPECT_LT(anisotropic, trilinear);
  constexpr double kTolerance = 0.002;
  EXPECT_NEAR(bilinear, 0.1860, kTolerance);
  EXPECT_NEAR(trilinear, 0.0734, kTolerance);
  EXPECT_NEAR(anisotropic, 0.0320, kTolerance);
}

}  // namespace
}  // namespace facet
