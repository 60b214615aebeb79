// Hand computations shared by the render tests: the exact 8-bit sRGB code of a linear value,
// primary rays through pixel centres, rendering a JSON scene written on the fly, and the occluder
// scenes with their analytic shadows that the shadow-map and ray-shadow tests both judge.
// Independent of facet's own matrices and resolve code.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <string>

#include "facet/facet.h"
#include "support/test_support.h"

namespace facet::test {

constexpr double kPi = 3.14159265358979323846;

inline int srgb8(double linear) {
  double c = std::clamp(linear, 0.0, 1.0);
  double e = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return int(std::floor(e * 255.0 + 0.5));
}

// Writes `json` (and optionally one more file beside it) into a scratch folder, loads and renders.
inline Framebuffer render_json(const std::string& test, const std::string& json,
                               const std::string& extra_file = "",
                               const std::string& extra_text = "") {
  std::string dir = scratch_dir(test);
  if (!extra_file.empty()) std::ofstream(dir + "/" + extra_file) << extra_text;
  std::ofstream(dir + "/scene.json") << json;
  Scene scene = Scene::load(dir + "/scene.json");
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);
  return frame;
}

struct Ray {
  glm::dvec3 origin, direction;
};

// The primary ray through the centre of pixel (x, y), for a camera as SPEC §3/§4 define it.
inline Ray pixel_ray(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov_y, int width,
                     int height, int x, int y) {
  glm::dvec3 forward = glm::normalize(target - eye);
  glm::dvec3 right = glm::normalize(glm::cross(forward, up));
  glm::dvec3 true_up = glm::cross(right, forward);
  double t = std::tan(fov_y * kPi / 360.0), aspect = double(width) / height;
  double nx = 2.0 * (x + 0.5) / width - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / height;
  return {eye, glm::normalize(forward + right * (nx * t * aspect) + true_up * (ny * t))};
}

// Where a ray meets the plane y = height.
inline glm::dvec3 hit_plane_y(const Ray& ray, double height) {
  return ray.origin + ((height - ray.origin.y) / ray.direction.y) * ray.direction;
}

inline int red(const Framebuffer& f, int x, int y) {
  return f.rgba8[(size_t(y) * f.width + x) * 4];
}

// The occluder scenes: a floor (albedo 0.5, y = 0) under one light, seen from straight above on a
// kOccluderImage² image, with a horizontal square occluder of half-size `half` at height `height`
// centred at (cx, cz). `shadows` is the scene's "shadows" mode; `occluder_material` its material.
constexpr int kOccluderImage = 160;

inline Framebuffer render_occluder(const std::string& name, const std::string& light, double cx,
                                   double cz, double half, double height,
                                   const std::string& shadows = "map",
                                   const std::string& occluder_material = R"({"kd": [0, 0, 0]})") {
  char occluder[1024];
  std::snprintf(occluder, sizeof occluder,
                R"({"primitive": "plane", "size": [%g, %g], "translate": [%g, %g, %g],
                    "material": %s})",
                2 * half, 2 * half, cx, height, cz, occluder_material.c_str());
  return render_json(name, std::string(R"({
    "camera": {"position": [0, 12, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov_y": 40},
    "image": {"width": 160, "height": 160},
    "render": {"shadows": ")") +
                               shadows + R"(", "shadow_map_size": 1024, "cull": "none"},
    "lights": [)" + light + R"(],
    "objects": [{"primitive": "plane", "size": [40, 40], "material": {"kd": [0.5, 0.5, 0.5]}}, )" +
                               occluder + "]}");
}

// For each floor pixel of an occluder scene: `shadowed(p)` says whether the occluder hides the
// light from p, and `margin(p)` how far p is from the shadow's edge (world units). Pixels nearer
// than `min_margin` to the edge, or not `judged` (hidden under the occluder from the camera), are
// not judged; every other one must be black in shadow and clearly lit outside it.
inline void expect_shadow(const Framebuffer& frame, const std::function<bool(glm::dvec3)>& shadowed,
                          const std::function<double(glm::dvec3)>& margin,
                          const std::function<bool(glm::dvec3)>& judged, const char* what,
                          double min_margin) {
  int lit_pixels = 0, dark_pixels = 0, wrong = 0;
  for (int y = 0; y < kOccluderImage; ++y) {
    for (int x = 0; x < kOccluderImage; ++x) {
      Ray ray =
          pixel_ray({0, 12, 0}, {0, 0, 0}, {0, 0, -1}, 40, kOccluderImage, kOccluderImage, x, y);
      glm::dvec3 p = hit_plane_y(ray, 0.0);
      if (!judged(p) || margin(p) < min_margin) continue;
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
inline double box_margin(glm::dvec3 p, double x0, double x1, double z0, double z1) {
  double dx = std::min(std::abs(p.x - x0), std::abs(p.x - x1));
  double dz = std::min(std::abs(p.z - z0), std::abs(p.z - z1));
  bool inside_x = p.x > x0 && p.x<x1, inside_z = p.z> z0 && p.z < z1;
  if (inside_x && inside_z) return std::min(dx, dz);
  if (inside_x) return dz;
  if (inside_z) return dx;
  return std::hypot(dx, dz);
}

// The three occluder cases, for any shadow mode: each renders its scene and judges every floor
// pixel at least `min_margin` from the analytic shadow edge.

// Directional light travelling along (1, -1, 0): a point at height h shadows the floor h further
// in +x. The occluder spans x ∈ [-1.1, 0.1] at `height`; `occluder_material` lets a test cut it,
// and the shadow is then only its opaque part, x < `opaque_x1`.
inline void check_directional_occluder(
    const std::string& name, const std::string& shadows, double min_margin, double height = 1.0,
    const std::string& occluder_material = R"({"kd": [0, 0, 0]})", double opaque_x1 = 0.1) {
  Framebuffer frame =
      render_occluder(name, R"({"type": "directional", "direction": [1, -1, 0], "irradiance": 2})",
                      -0.5, 0.0, 0.6, height, shadows, occluder_material);
  double x0 = -1.1 + height, x1 = opaque_x1 + height, z0 = -0.6, z1 = 0.6;
  expect_shadow(
      frame, [&](glm::dvec3 p) { return p.x > x0 && p.x < x1 && p.z > z0 && p.z < z1; },
      [&](glm::dvec3 p) { return box_margin(p, x0, x1, z0, z1); },
      // Under the occluder itself the camera sees the occluder, not the floor.
      [&](glm::dvec3 p) {
        return box_margin(p, -1.1, 0.1, -0.6, 0.6) > 0.3 &&
               !(p.x > -1.1 && p.x < 0.1 && std::abs(p.z) < 0.6);
      },
      name.c_str(), min_margin);
}

// Spot light at (0, 4, 0) pointing down; occluder at height 2: its shadow is twice its size.
inline void check_spot_occluder(const std::string& name, const std::string& shadows,
                                double min_margin) {
  Framebuffer frame = render_occluder(
      name,
      R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "power": 2000,
          "inner_angle": 50, "outer_angle": 60})",
      0.5, 0.0, 0.4, 2.0, shadows);
  double x0 = 0.2, x1 = 1.8, z0 = -0.8, z1 = 0.8;
  expect_shadow(
      frame, [&](glm::dvec3 p) { return p.x > x0 && p.x < x1 && p.z > z0 && p.z < z1; },
      [&](glm::dvec3 p) { return box_margin(p, x0, x1, z0, z1); },
      [&](glm::dvec3 p) {
        bool under = p.x > 0.1 && p.x < 0.9 && std::abs(p.z) < 0.4;
        return !under && box_margin(p, 0.1, 0.9, -0.4, 0.4) > 0.2 && std::hypot(p.x, p.z) < 4.0;
      },
      name.c_str(), min_margin);
}

// Point light at (0, 2, 0); occluder at height 1 spanning x ∈ [0.5, 1.5]: the shadow on the floor
// spans x ∈ [1, 3], |z| < 1 (for a cube map: across x = 2, where its -Y face meets its +X face).
inline void check_point_occluder(const std::string& name, const std::string& shadows,
                                 double min_margin) {
  Framebuffer frame =
      render_occluder(name, R"({"type": "point", "position": [0, 2, 0], "power": 3000})", 1.0, 0.0,
                      0.5, 1.0, shadows);
  auto shadowed = [](glm::dvec3 p) {
    // Project p towards the light onto the occluder's height (y = 1): halfway.
    double ox = p.x / 2.0, oz = p.z / 2.0;
    return ox > 0.5 && ox < 1.5 && std::abs(oz) < 0.5;
  };
  expect_shadow(
      frame, shadowed,
      // The shadow is the occluder scaled ×2 about the light's foot, so margins scale ×2 too.
      [](glm::dvec3 p) {
        return 2.0 * box_margin(glm::dvec3(p.x / 2, 0, p.z / 2), 0.5, 1.5, -0.5, 0.5);
      },
      [](glm::dvec3 p) {
        bool under = p.x > 0.5 && p.x < 1.5 && std::abs(p.z) < 0.5;
        return !under && box_margin(p, 0.5, 1.5, -0.5, 0.5) > 0.3;
      },
      name.c_str(), min_margin);
}

}  // namespace facet::test
