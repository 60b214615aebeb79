// Shadow maps (SPEC §5, `shadows: map`): shadow edges where the geometry puts them, for a
// directional light (orthographic map), a spot light (perspective map) and a point light whose
// shadow crosses an edge of its cube map. The floor is seen from straight above; every pixel more
// than a safety margin from the analytic shadow edge must be fully lit or fully shadowed.
#include <gtest/gtest.h>

#include <functional>

#include "pipeline/analytic.h"

namespace facet {
namespace {

using namespace facet::test;

constexpr int kSize = 160;

// Renders a floor (albedo 0.5, y = 0) under one light with a horizontal square occluder of
// half-size `half` at height `height` centred at (cx, cz), seen from above.
Framebuffer render_occluder(const std::string& name, const std::string& light, double cx,
                            double cz, double half, double height) {
  char occluder[512];
  std::snprintf(occluder, sizeof occluder,
                R"({"primitive": "plane", "size": [%g, %g], "translate": [%g, %g, %g],
                    "material": {"kd": [0, 0, 0]}})",
                2 * half, 2 * half, cx, height, cz);
  return render_json(name, std::string(R"({
    "camera": {"position": [0, 12, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov_y": 40},
    "image": {"width": 160, "height": 160},
    "render": {"shadows": "map", "shadow_map_size": 1024, "cull": "none"},
    "lights": [)") + light + R"(],
    "objects": [{"primitive": "plane", "size": [40, 40], "material": {"kd": [0.5, 0.5, 0.5]}}, )" +
                                  occluder + "]}");
}

// For each floor pixel: `shadowed(p)` says whether the occluder hides the light from p, and
// `margin(p)` how far p is from the shadow's edge (world units). Pixels nearer than kMargin to the
// edge, or hidden under the occluder from the camera, are not judged.
void expect_shadow(const Framebuffer& frame, const std::function<bool(glm::dvec3)>& shadowed,
                   const std::function<double(glm::dvec3)>& margin,
                   const std::function<bool(glm::dvec3)>& judged, const char* what) {
  constexpr double kMargin = 0.08;
  int lit_pixels = 0, dark_pixels = 0, wrong = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      Ray ray = pixel_ray({0, 12, 0}, {0, 0, 0}, {0, 0, -1}, 40, kSize, kSize, x, y);
      glm::dvec3 p = hit_plane_y(ray, 0.0);
      if (!judged(p) || margin(p) < kMargin) continue;
      bool dark = shadowed(p);
      int value = red(frame, x, y);
      bool ok = dark ? value == 0 : value > 20;
      (dark ? dark_pixels : lit_pixels)++;
      if (!ok && ++wrong <= 5)
        ADD_FAILURE() << what << ": pixel " << x << "," << y << " (floor " << p.x << "," << p.z
                      << ") = " << value << (dark ? ", expected shadow" : ", expected light");
    }
  }
  EXPECT_GT(dark_pixels, 100) << what;
  EXPECT_GT(lit_pixels, 100) << what;
  EXPECT_EQ(wrong, 0) << what;
}

// Distance from p to the boundary of the axis-aligned square [x0,x1]×[z0,z1] (either side).
double box_margin(glm::dvec3 p, double x0, double x1, double z0, double z1) {
  double dx = std::min(std::abs(p.x - x0), std::abs(p.x - x1));
  double dz = std::min(std::abs(p.z - z0), std::abs(p.z - z1));
  bool inside_x = p.x > x0 && p.x < x1, inside_z = p.z > z0 && p.z < z1;
  if (inside_x && inside_z) return std::min(dx, dz);
  if (inside_x) return dz;
  if (inside_z) return dx;
  return std::hypot(dx, dz);
}

TEST(Shadows, DirectionalShadowIsTheOccluderSlidAlongTheLight) {
  // Light travelling along (1, -1, 0): a point at height h shadows the floor h further in +x.
  Framebuffer frame = render_occluder("shadow_directional",
                                      R"({"type": "directional", "direction": [1, -1, 0], "irradiance": 2})",
                                      -0.5, 0.0, 0.6, 1.0);
  double x0 = -1.1 + 1.0, x1 = 0.1 + 1.0, z0 = -0.6, z1 = 0.6;
  expect_shadow(
      frame, [&](glm::dvec3 p) { return p.x > x0 && p.x < x1 && p.z > z0 && p.z < z1; },
      [&](glm::dvec3 p) { return box_margin(p, x0, x1, z0, z1); },
      // Under the occluder itself the camera sees the occluder, not the floor.
      [&](glm::dvec3 p) { return box_margin(p, -1.1, 0.1, -0.6, 0.6) > 0.3 && !(p.x > -1.1 && p.x < 0.1 && std::abs(p.z) < 0.6); },
      "directional");
}

TEST(Shadows, SpotShadowIsTheOccluderProjectedFromTheLight) {
  // Light at (0, 4, 0) pointing down; occluder at height 2: its shadow is twice its size.
  Framebuffer frame = render_occluder(
      "shadow_spot",
      R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "power": 2000,
          "inner_angle": 50, "outer_angle": 60})",
      0.5, 0.0, 0.4, 2.0);
  double x0 = 0.2, x1 = 1.8, z0 = -0.8, z1 = 0.8;
  expect_shadow(
      frame, [&](glm::dvec3 p) { return p.x > x0 && p.x < x1 && p.z > z0 && p.z < z1; },
      [&](glm::dvec3 p) { return box_margin(p, x0, x1, z0, z1); },
      [&](glm::dvec3 p) {
        bool under = p.x > 0.1 && p.x < 0.9 && std::abs(p.z) < 0.4;
        return !under && box_margin(p, 0.1, 0.9, -0.4, 0.4) > 0.2 && std::hypot(p.x, p.z) < 4.0;
      },
      "spot");
}

TEST(Shadows, PointShadowContinuesAcrossCubeFaces) {
  // Light at (0, 2, 0); occluder at height 1 spanning x ∈ [0.5, 1.5]: the shadow on the floor
  // spans x ∈ [1, 3], |z| < 1, across x = 2 where the cube's -Y face meets its +X face.
  Framebuffer frame = render_occluder("shadow_point",
                                      R"({"type": "point", "position": [0, 2, 0], "power": 3000})",
                                      1.0, 0.0, 0.5, 1.0);
  auto shadowed = [](glm::dvec3 p) {
    // Project p towards the light onto the occluder's height (y = 1): halfway.
    double ox = p.x / 2.0, oz = p.z / 2.0;
    return ox > 0.5 && ox < 1.5 && std::abs(oz) < 0.5;
  };
  expect_shadow(
      frame, shadowed,
      // The shadow is the occluder scaled ×2 about the light's foot, so margins scale ×2 too.
      [](glm::dvec3 p) { return 2.0 * box_margin(glm::dvec3(p.x / 2, 0, p.z / 2), 0.5, 1.5, -0.5, 0.5); },
      [](glm::dvec3 p) {
        bool under = p.x > 0.5 && p.x < 1.5 && std::abs(p.z) < 0.5;
        return !under && box_margin(p, 0.5, 1.5, -0.5, 0.5) > 0.3;
      },
      "point");
}

}  // namespace
}  // namespace facet
