#include "scene/light_rig.h"

#include <glm/geometric.hpp>

#include "core/vec3_conversion.h"

namespace facet {
namespace {

// A directional light arriving from `towards_light` (in the camera's frame: right, up, back
// towards the eye) with irradiance E.
Light camera_light(const glm::mat3& camera_frame, glm::vec3 towards_light, float irradiance) {
  Light light;
  light.type = LightType::kDirectional;
  light.direction = -glm::normalize(camera_frame * towards_light);
  light.irradiance = irradiance;
  return light;
}

}  // namespace

void frame_lighting(const SceneData& scene, const Camera& camera, LightRig rig,
                    FrameLighting& out) {
  out.lights.assign(scene.lights.begin(), scene.lights.end());
  out.ambient = scene.ambient;
  if (rig == LightRig::kNone) return;
  const glm::vec3 eye = to_glm_vec3(camera.position);
  const glm::vec3 forward = glm::normalize(to_glm_vec3(camera.look_at) - eye);
  const glm::vec3 right = glm::normalize(glm::cross(forward, to_glm_vec3(camera.up)));
  const glm::mat3 camera_frame(right, glm::cross(right, forward), -forward);
  if (rig == LightRig::kHeadlight) {
    out.lights.push_back(camera_light(camera_frame, {0, 0, 1}, 2.5f));
    return;
  }
  // The key gives the shape, the fill (about a third of it) opens the shadows, the rim
  // separates the silhouette from the background; with kd 0.8 a surface facing the key comes
  // out at about 0.6 linear.
  out.lights.push_back(camera_light(camera_frame, {-0.5f, 0.6f, 0.65f}, 2.4f));
  out.lights.push_back(camera_light(camera_frame, {0.75f, 0.1f, 0.65f}, 0.9f));
  out.lights.push_back(camera_light(camera_frame, {0.3f, 0.7f, -0.65f}, 1.6f));
  out.ambient += glm::vec3(0.05f);
}

bool has_any_light(const SceneData& scene, const FrameLighting& lighting) {
  if (!lighting.lights.empty() || lighting.ambient != glm::vec3(0.0f)) return true;
  for (const Material& material : scene.materials)
    if (material.ke != glm::vec3(0.0f) || material.map_ke >= 0) return true;
  return false;
}

}  // namespace facet
