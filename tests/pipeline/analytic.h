// Hand computations shared by the render tests: the exact 8-bit sRGB code of a linear value,
// primary rays through pixel centres, and rendering a JSON scene written on the fly. Independent
// of facet's own matrices and resolve code.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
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

inline int red(const Framebuffer& f, int x, int y) { return f.rgba8[(size_t(y) * f.width + x) * 4]; }

}  // namespace facet::test
