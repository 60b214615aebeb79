// Ray-traced shadows (SPEC §5, `shadows: ray`): the occluder scenes of test_shadows.cpp judged
// with a much smaller margin (rays are exact, so only the test's own double-precision floor point
// and the renderer's float interpolation differ), an alpha-tested occluder that casts only from
// its opaque half (SPEC §4), a sphere that must not shadow its own lit side, and the BVH cache.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <memory>

#include "io/image_io.h"
#include "pipeline/analytic.h"
#include "scene/primitives.h"
#include "shading/ray_shadows.h"

namespace facet {
namespace {

using namespace facet::test;

// 2 cm: well under a pixel of these scenes (5.5 cm of floor), so every pixel but those the shadow
// edge runs through is judged.
constexpr double kRayMargin = 0.02;

#define FACET_REQUIRE_RAY_SHADOWS() \
  if (!kRayShadowsAvailable) GTEST_SKIP() << "built without Embree: no ray shadows"

TEST(RayShadows, DirectionalShadowIsTheOccluderSlidAlongTheLight) {
  FACET_REQUIRE_RAY_SHADOWS();
  check_directional_occluder("ray_directional", "ray", kRayMargin);
}

TEST(RayShadows, SpotShadowIsTheOccluderProjectedFromTheLight) {
  FACET_REQUIRE_RAY_SHADOWS();
  check_spot_occluder("ray_spot", "ray", kRayMargin);
}

TEST(RayShadows, PointShadowIsTheOccluderProjectedFromTheLight) {
  FACET_REQUIRE_RAY_SHADOWS();
  check_point_occluder("ray_point", "ray", kRayMargin);
}

// A 16×8 texture whose left half (u < 0.5) is opaque and right half transparent, either as a grey
// map_d (value = alpha) or as an RGBA map_Kd (alpha channel), written with facet's own PNG writer.
std::string write_half_transparent(const std::string& name, int channels) {
  Image8 image;
  image.width = 16;
  image.height = 8;
  image.channels = channels;
  image.pixels.assign(size_t(image.width) * image.height * channels, 255);
  for (int y = 0; y < image.height; ++y)
    for (int x = image.width / 2; x < image.width; ++x)
      for (int c = 0; c < channels; ++c)
        if (channels == 1 || c == 3) image.pixels[(size_t(y) * image.width + x) * channels + c] = 0;
  std::string path = scratch_dir(name + "_texture") + "/half.png";
  write_png(path, image);
  return path;
}

// The occluder spans x ∈ [-1.1, 0.1] and its u runs along +x, so only x ∈ [-1.1, -0.5] is opaque
// (bilinear alpha crosses 0.5 exactly at u = 0 and u = 0.5 on this texture). At height 2 the
// shadow is that strip slid 2 along +x, x ∈ [0.9, 1.5], and the floor the transparent half would
// have shadowed, x ∈ [1.5, 2.1], stays lit; both are clear of the occluder in the camera's view.
TEST(RayShadows, AlphaTestedOccluderCastsOnlyFromItsOpaqueHalf) {
  FACET_REQUIRE_RAY_SHADOWS();
  std::string map_d = write_half_transparent("ray_alpha_map_d", 1);
  check_directional_occluder("ray_alpha_map_d", "ray", kRayMargin, 2.0,
                             R"({"kd": [0, 0, 0], "map_d": ")" + map_d + R"("})", -0.5);
  std::string map_kd = write_half_transparent("ray_alpha_map_kd", 4);
  check_directional_occluder(
      "ray_alpha_map_kd", "ray", kRayMargin, 2.0,
      R"({"kd": [0, 0, 0], "map_kd": ")" + map_kd + R"(", "alpha_test": true})", -0.5);
}

// A tessellated sphere lit from the front: wherever the exact sphere has n·l > 0.1, the ray
// shadows must leave the image exactly as with shadows off (no acne from the surface hitting
// itself). Below 0.1 the facets' geometric normals may turn away from the light (the shadow
// terminator problem), which is the mesh's shape, not self-intersection.
TEST(RayShadows, LitSphereDoesNotShadowItself) {
  FACET_REQUIRE_RAY_SHADOWS();
  constexpr int kSize = 160;
  const glm::dvec3 eye{0, 0, 5};
  struct Case {
    const char* name;
    const char* light;
    bool directional;
    glm::dvec3 direction, position;  // directional: direction; point: position
  };
  const Case cases[] = {
      {"directional",
       R"({"type": "directional", "direction": [-1, -0.5, -1], "irradiance": 3})",
       true,
       {-1, -0.5, -1},
       {}},
      {"point", R"({"type": "point", "position": [3, 2, 4], "power": 2000})", false, {}, {3, 2, 4}},
  };
  for (const Case& c : cases) {
    auto render = [&](const char* shadows) {
      return render_json(std::string("ray_sphere_") + c.name + "_" + shadows, std::string(R"({
        "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 40},
        "image": {"width": 160, "height": 160},
        "render": {"shadows": ")") + shadows + R"("},
        "lights": [)" + c.light + R"(],
        "objects": [{"primitive": "sphere", "radius": 1, "segments": 48, "rings": 24,
                     "material": {"kd": [0.8, 0.8, 0.8], "ks": [0.3, 0.3, 0.3], "ns": 32}}]})");
    };
    Framebuffer off = render("off"), ray = render("ray");
    int judged = 0, wrong = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        Ray r = pixel_ray(eye, {0, 0, 0}, {0, 1, 0}, 40, kSize, kSize, x, y);
        // |o + t d|² = 1 with |d| = 1: the nearer root.
        double b = glm::dot(r.origin, r.direction), q = glm::dot(r.origin, r.origin) - 1.0;
        if (b * b - q <= 0) continue;
        glm::dvec3 n = r.origin + (-b - std::sqrt(b * b - q)) * r.direction;
        glm::dvec3 l =
            c.directional ? -glm::normalize(c.direction) : glm::normalize(c.position - n);
        if (glm::dot(n, l) <= 0.1) continue;
        ++judged;
        size_t i = (size_t(y) * kSize + x) * 4;
        bool same = off.rgba8[i] == ray.rgba8[i] && off.rgba8[i + 1] == ray.rgba8[i + 1] &&
                    off.rgba8[i + 2] == ray.rgba8[i + 2];
        if (!same && ++wrong <= 5)
          ADD_FAILURE() << c.name << ": pixel " << x << "," << y << " (n·l " << glm::dot(n, l)
                        << ") = " << int(ray.rgba8[i]) << " with ray shadows, " << int(off.rgba8[i])
                        << " without";
      }
    }
    EXPECT_GT(judged, 2000) << c.name;
    EXPECT_EQ(wrong, 0) << c.name;
  }
}

// The BVH is built once per scene and kept while the geometry stays the same; moving an object
// rebuilds it. Queries RayShadows itself.
TEST(RayShadows, BvhIsCachedUntilTheGeometryChanges) {
  FACET_REQUIRE_RAY_SHADOWS();
  SceneData scene;
  scene.materials.push_back(Material{});
  Object occluder;
  occluder.geometry = std::make_shared<MeshGeometry>(make_plane({2, 2}, {1, 1}));
  occluder.model = glm::translate(glm::mat4(1.0f), glm::vec3(0, 1, 0));
  occluder.materials = {0};
  scene.objects.push_back(occluder);
  Light sun;
  sun.type = LightType::kDirectional;
  sun.direction = {0, -1, 0};
  scene.lights.push_back(sun);

  RayShadows rays;
  EXPECT_TRUE(rays.update(scene, 1));
  EXPECT_FALSE(rays.update(scene, 1));
  const glm::vec3 up{0, 1, 0};
  EXPECT_EQ(rays.visibility(scene.lights[0], {0, 0, 0}, up), 0.0f);
  EXPECT_EQ(rays.visibility(scene.lights[0], {3, 0, 0}, up), 1.0f);
  // The occluder's own top is lit: its lifted origin starts above it.
  EXPECT_EQ(rays.visibility(scene.lights[0], {0, 1, 0}, up), 1.0f);
  EXPECT_GT(rays.origin_offset(), 0.0f);
  EXPECT_LT(rays.origin_offset(), 1e-3f);

  scene.objects[0].model = glm::translate(glm::mat4(1.0f), glm::vec3(3, 1, 0));
  EXPECT_TRUE(rays.update(scene, 1));
  EXPECT_EQ(rays.visibility(scene.lights[0], {0, 0, 0}, up), 1.0f);
  EXPECT_EQ(rays.visibility(scene.lights[0], {3, 0, 0}, up), 0.0f);
}

// A build without Embree refuses `ray` with a clear input error (exit 2 in the CLI) instead of
// rendering without shadows.
TEST(RayShadows, RefusedWithoutEmbree) {
  if (kRayShadowsAvailable) GTEST_SKIP() << "built with Embree";
  try {
    render_json("ray_refused", R"({"render": {"shadows": "ray"},
      "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": 1}]})");
    ADD_FAILURE() << "rendered ray shadows without Embree";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("need Embree"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace facet
