// The alpha test (SPEC §4) through the masked raster path: a plane whose map_d is opaque on one
// half is cut exactly at the half's UV boundary, in the image and in the shadow it casts.
#include <gtest/gtest.h>

#include "io/image_io.h"
#include "pipeline/analytic.h"

namespace facet {
namespace {

using namespace facet::test;

// An 8×8 RGBA mask: columns 0-3 (u < 0.5) transparent, 4-7 opaque.
void write_half_mask(const std::string& path) {
  Image8 mask;
  mask.width = mask.height = 8;
  mask.channels = 4;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      mask.pixels.insert(mask.pixels.end(), {255, 255, 255, uint8_t(x < 4 ? 0 : 255)});
  write_png(path, mask);
}

TEST(AlphaTest, CutsTheSurfaceWhereAlphaIsBelowOneHalf) {
  std::string dir = scratch_dir("alpha_image");
  write_half_mask(dir + "/mask.png");
  // Plane 2×2 facing the camera (+Z), emissive white; u runs along +x.
  std::ofstream(dir + "/scene.json") << R"({
    "camera": {"position": [0, 0, 3], "fov_y": 60},
    "image": {"width": 96, "height": 96},
    "render": {"filter": "nearest", "msaa": 4},
    "objects": [{"primitive": "plane", "size": [2, 2], "rotate": [90, 0, 0],
                 "material": {"kd": [0, 0, 0], "ke": [1, 1, 1], "map_d": "mask.png"}}]})";
  Scene scene = Scene::load(dir + "/scene.json");
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);
  int opaque = 0, cut = 0;
  for (int y = 0; y < 96; ++y) {
    for (int x = 0; x < 96; ++x) {
      Ray ray = pixel_ray({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 60, 96, 96, x, y);
      glm::dvec3 p = ray.origin + (-ray.origin.z / ray.direction.z) * ray.direction;
      // Judge pixels whose whole footprint (±0.6 px ≈ ±0.025 m here) is on one side.
      if (std::abs(p.y) > 0.97 || std::abs(p.x) > 0.97 || std::abs(p.x) < 0.03) continue;
      int expected = p.x > 0 ? 255 : 0;
      EXPECT_EQ(red(frame, x, y), expected) << "pixel " << x << "," << y << " at x = " << p.x;
      (p.x > 0 ? opaque : cut)++;
    }
  }
  EXPECT_GT(opaque, 500);
  EXPECT_GT(cut, 500);
}

TEST(AlphaTest, CutsTheShadowToo) {
  std::string dir = scratch_dir("alpha_shadow");
  write_half_mask(dir + "/mask.png");
  // The same half-cut plane, horizontal at height 1 above a floor, lit straight from above.
  std::ofstream(dir + "/scene.json") << R"({
    "camera": {"position": [0, 8, 0.001], "look_at": [0, 0, 0], "fov_y": 40},
    "image": {"width": 120, "height": 120},
    "render": {"filter": "nearest", "shadows": "map", "shadow_map_size": 1024},
    "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": 2}],
    "objects": [
      {"primitive": "plane", "size": [20, 20], "material": {"kd": [0.5, 0.5, 0.5]}},
      {"primitive": "plane", "size": [2, 2], "translate": [0, 1, 0],
       "material": {"kd": [0, 0, 0], "map_d": "mask.png"}}]})";
  Scene scene = Scene::load(dir + "/scene.json");
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);
  int lit_floor = 0, shadowed_floor = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 120; ++x) {
      Ray ray = pixel_ray({0, 8, 0.001}, {0, 0, 0}, {0, 1, 0}, 40, 120, 120, x, y);
      glm::dvec3 p = hit_plane_y(ray, 0.0);
      // Through the cut half (x < 0) the camera sees the floor, which the cut half must not
      // shadow.
      if (std::abs(p.z) > 0.9 || p.x > -0.1 || p.x < -0.9) continue;
      EXPECT_GT(red(frame, x, y), 100) << "pixel " << x << "," << y << " under the cut half";
      ++lit_floor;
    }
  }
  // The opaque half (x ∈ [0, 1]) does cast one: with the light along (1, -1, 0) it falls beside
  // the plane, at x ∈ [1, 2], where the camera sees it.
  std::ofstream(dir + "/scene.json") << R"({
    "camera": {"position": [0, 8, 0.001], "look_at": [0, 0, 0], "fov_y": 40},
    "image": {"width": 120, "height": 120},
    "render": {"filter": "nearest", "shadows": "map", "shadow_map_size": 1024},
    "lights": [{"type": "directional", "direction": [1, -1, 0], "irradiance": 2}],
    "objects": [
      {"primitive": "plane", "size": [20, 20], "material": {"kd": [0.5, 0.5, 0.5]}},
      {"primitive": "plane", "size": [2, 2], "translate": [0, 1, 0],
       "material": {"kd": [0, 0, 0], "map_d": "mask.png"}}]})";
  Scene tilted = Scene::load(dir + "/scene.json");
  renderer.render(tilted, frame);
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 120; ++x) {
      Ray ray = pixel_ray({0, 8, 0.001}, {0, 0, 0}, {0, 1, 0}, 40, 120, 120, x, y);
      glm::dvec3 p = hit_plane_y(ray, 0.0);
      if (std::abs(p.z) > 0.9 || p.x < 1.1 || p.x > 1.9) continue;
      EXPECT_EQ(red(frame, x, y), 0) << "pixel " << x << "," << y << " in the opaque half's shadow";
      ++shadowed_floor;
    }
  }
  EXPECT_GT(lit_floor, 100);
  EXPECT_GT(shadowed_floor, 100);
}

}  // namespace
}  // namespace facet
