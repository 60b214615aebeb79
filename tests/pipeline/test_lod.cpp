// Texture level of detail from the analytic derivatives (SPEC §4): for screen-aligned triangles
// with known constant UV derivatives, λ = log2 ρ and the anisotropic probe count and level
// N = min(⌈ρmax/ρmin⌉, max), λ = log2(ρmax/N) come out as the formulas say.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/interpolate.h"
#include "pipeline/screen_scene.h"

namespace facet {
namespace {

using test::TestScene;

// A 64-pixel right triangle with uv (0,0) at (0,0), `uv_x` at (64,0) and `uv_y` at (0,64):
// ∂uv/∂x = uv_x/64, ∂uv/∂y = uv_y/64 everywhere. w varies per vertex when `w` differs from 1
// only in a common factor, which changes nothing on screen or in the derivatives.
UvGradient gradient_of(glm::vec2 uv_x, glm::vec2 uv_y, double w = 1.0) {
  TestScene scene(128, 128, 1);
  uint32_t a = scene.vertex(0, 0, 0, w), b = scene.vertex(0, 64, 0, w),
           c = scene.vertex(64, 0, 0, w);
  scene.triangle(a, b, c);
  scene.vertices.uv = {glm::vec2(0.0f), uv_y, uv_x};
  std::vector<TriangleAttributes> attributes;
  std::vector<TriangleSetup> setups = scene.setup(&attributes);
  EXPECT_EQ(setups.size(), 1u);
  PixelBarycentrics pb = interpolate_pixel(setups[0], attributes[0], 10, 20);
  return uv_gradient(scene.vertices.uv.data(), attributes[0].vertex, pb);
}

TextureView texture_of_size(int width, int height) {
  TextureView texture;
  texture.levels[0] = {nullptr, width, height};
  texture.level_count = 1;
  return texture;
}

TEST(Lod, IsotropicFootprint) {
  TextureView texture = texture_of_size(256, 256);
  // 1 UV unit over 64 pixels on a 256-texel texture: 4 texels per pixel, λ = 2.
  for (double w : {1.0, 3.0}) {
    UvGradient g = gradient_of({1.0f, 0.0f}, {0.0f, 1.0f}, w);
    EXPECT_NEAR(g.dx.x, 1.0 / 64, 1e-6);
    EXPECT_NEAR(g.dy.y, 1.0 / 64, 1e-6);
    EXPECT_NEAR(texture_lod(texture, g), 2.0, 0.01);
  }
  // Magnification: 0.25 UV over 64 px = 1 texel per pixel → λ = 0; 1/8 of that → λ = -3.
  EXPECT_NEAR(texture_lod(texture, gradient_of({0.25f, 0}, {0, 0.25f})), 0.0, 0.01);
  EXPECT_NEAR(texture_lod(texture, gradient_of({1 / 32.0f, 0}, {0, 1 / 32.0f})), -3.0, 0.01);
  // ρ is the longer of the two footprint vectors: here ∂/∂y, 16 texels → λ = 4.
  EXPECT_NEAR(texture_lod(texture, gradient_of({0.5f, 0}, {0, 4.0f})), 4.0, 0.01);
}

TEST(Lod, NonSquareTextureScalesEachAxis) {
  TextureView texture = texture_of_size(512, 64);
  // ∂u/∂x = 1/64 → 8 texels along u; ∂v/∂y = 1/64 → 1 texel along v: ρ = 8, λ = 3.
  EXPECT_NEAR(texture_lod(texture, gradient_of({1, 0}, {0, 1})), 3.0, 0.01);
}

TEST(Lod, AnisotropicProbesAndLevel) {
  TextureView texture = texture_of_size(256, 256);
  // ρx = 2·256/64 = 8 texels, ρy = 0.5·256/64 = 2: ratio 4 → 4 probes at λ = log2(8/4) = 1.
  UvGradient g = gradient_of({2.0f, 0.0f}, {0.0f, 0.5f});
  AnisotropicFootprint f = anisotropic_footprint(texture, g, 16);
  EXPECT_EQ(f.probes, 4);
  EXPECT_NEAR(f.lod, 1.0, 0.01);
  EXPECT_NEAR(f.major_axis.x, 2.0 / 64, 1e-6);
  // Capped at anisotropy 2: 2 probes at λ = log2(8/2) = 2.
  f = anisotropic_footprint(texture, g, 2);
  EXPECT_EQ(f.probes, 2);
  EXPECT_NEAR(f.lod, 2.0, 0.01);
  // A ratio of 2.5 rounds up to 3 probes, λ = log2(10/3).
  g = gradient_of({0.5f, 0.0f}, {0.0f, 2.5f * 0.5f});
  f = anisotropic_footprint(texture, g, 16);
  EXPECT_EQ(f.probes, 3);
  EXPECT_NEAR(f.lod, std::log2(5.0 / 3.0), 0.01);
  // Rotated 30°: the footprint's lengths, not its axes, decide.
  float c = std::cos(0.5236f), s = std::sin(0.5236f);
  g = gradient_of({2.0f * c, 2.0f * s}, {-0.5f * s, 0.5f * c});
  f = anisotropic_footprint(texture, g, 16);
  EXPECT_EQ(f.probes, 4);
  EXPECT_NEAR(f.lod, 1.0, 0.01);
}

}  // namespace
}  // namespace facet
