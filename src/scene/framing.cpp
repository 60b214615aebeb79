#include "scene/framing.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "core/vec3_conversion.h"

namespace facet {
namespace {

// The sphere around the scene's world bounds (a point of 1 mm for an empty scene).
void bounding_sphere(const SceneData& scene, glm::vec3& centre, float& radius) {
  glm::vec3 lo, hi;
  scene.world_bounds(lo, hi);
  centre = 0.5f * (lo + hi);
  radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
}

}  // namespace

void frame_scene(SceneData& scene, const Orbit& orbit) {
  glm::vec3 centre;
  float radius;
  bounding_sphere(scene, centre, radius);
  Camera& camera = scene.camera;
  const float aspect = float(scene.options.width) / float(scene.options.height);
  // 5% to spare, so the silhouette does not touch the border.
  const float framed = radius * 1.05f;
  float distance = orbit.distance;
  if (camera.projection == Projection::kOrthographic) {
    camera.ortho_height = 2.0f * framed / std::min(1.0f, aspect);
    if (distance <= 0.0f) distance = 2.0f * radius;
  } else if (distance <= 0.0f) {
    const float half_fov = glm::radians(camera.fov_y_degrees) * 0.5f;
    const float half_fov_min = std::min(half_fov, std::atan(std::tan(half_fov) * aspect));
    distance = framed / std::sin(half_fov_min);
  }
  const float azimuth = glm::radians(orbit.azimuth_degrees);
  const float elevation = glm::radians(orbit.elevation_degrees);
  const glm::vec3 outward(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                          std::cos(azimuth) * std::cos(elevation));
  // +Y, but within a degree of a pole, where +Y is (nearly) the view direction, the orbit's
  // tangent towards +Y: perpendicular to the view, and turning with the azimuth.
  const glm::vec3 up =
      std::abs(orbit.elevation_degrees) < 89.0f
          ? glm::vec3(0, 1, 0)
          : glm::vec3(-std::sin(azimuth) * std::sin(elevation), std::cos(elevation),
                      -std::cos(azimuth) * std::sin(elevation));
  camera.position = to_vec3_array(centre + outward * distance);
  camera.look_at = to_vec3_array(centre);
  camera.up = to_vec3_array(up);
  // A fitted camera's planes as they are now, kept for when only one of them is given later;
  // a scene file's own planes stay (SPEC §3).
  if (!camera.fit_depth_range) return;
  const Camera fitted = frame_camera(scene, camera);
  camera.near_plane = fitted.near_plane;
  camera.far_plane = fitted.far_plane;
}

Camera frame_camera(const SceneData& scene, const Camera& camera) {
  if (!camera.fit_depth_range) return camera;
  glm::vec3 lo, hi;
  scene.world_bounds(lo, hi);
  const glm::vec3 eye = to_glm_vec3(camera.position);
  const glm::vec3 forward = glm::normalize(to_glm_vec3(camera.look_at) - eye);
  float nearest = INFINITY, farthest = -INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z);
    const float depth = glm::dot(p - eye, forward);
    nearest = std::min(nearest, depth);
    farthest = std::max(farthest, depth);
  }
  // 1% of the scene's size beyond each end keeps the extreme points off the clip planes.
  const float margin = std::max(0.01f * glm::length(hi - lo), 1e-6f);
  Camera fitted = camera;
  fitted.far_plane = std::max(farthest + margin, 2.0f * margin);
  fitted.near_plane = std::max(nearest - margin, fitted.far_plane * 1e-3f);
  return fitted;
}

glm::mat4 up_axis_rotation(Axis axis) {
  // Exact quarter turns, by where each axis goes (glm's columns), not through cos 90° ≈ -4e-8.
  const auto turn = [](glm::vec3 x, glm::vec3 y, glm::vec3 z) {
    return glm::mat4(glm::vec4(x, 0), glm::vec4(y, 0), glm::vec4(z, 0), glm::vec4(0, 0, 0, 1));
  };
  switch (axis) {
    case Axis::kPlusX:  // 90° about Z
      return turn({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
    case Axis::kMinusX:  // -90° about Z
      return turn({0, -1, 0}, {1, 0, 0}, {0, 0, 1});
    case Axis::kPlusY:
      return glm::mat4(1.0f);
    case Axis::kMinusY:  // 180° about X
      return turn({1, 0, 0}, {0, -1, 0}, {0, 0, -1});
    case Axis::kPlusZ:  // -90° about X
      return turn({1, 0, 0}, {0, 0, -1}, {0, 1, 0});
    case Axis::kMinusZ:  // 90° about X
      return turn({1, 0, 0}, {0, 0, 1}, {0, -1, 0});
  }
  return glm::mat4(1.0f);
}

}  // namespace facet
