#include "shading/shadow_map.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace facet {
namespace {

// Any vector not parallel to d, for a view's up.
glm::vec3 up_for(glm::vec3 d) {
  return std::abs(d.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
}

// Sets the face's matrix and axes; its depth storage is kept.
void aim_face(ShadowFace& face, glm::vec3 eye, glm::vec3 forward, glm::vec3 up,
              const glm::mat4& proj) {
  face.forward = forward;
  face.right = glm::normalize(glm::cross(forward, up));
  face.up = glm::cross(face.right, forward);
  face.view_projection = proj * glm::lookAt(eye, eye + forward, up);
}

}  // namespace

ShadowMap plan_shadow_map(const Light& light, int size, glm::vec3 lo, glm::vec3 hi) {
  ShadowMap map;
  plan_shadow_map(light, size, lo, hi, map);
  return map;
}

void plan_shadow_map(const Light& light, int size, glm::vec3 lo, glm::vec3 hi, ShadowMap& map) {
  map.type = light.type;
  map.size = size;
  map.light_position = light.position;
  glm::vec3 centre = 0.5f * (lo + hi);
  float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  if (light.type == LightType::kDirectional) {
    // An orthographic box around the scene's bounding sphere, looking along the light.
    glm::vec3 d = light.direction;
    glm::mat4 proj = glm::ortho(-radius, radius, -radius, radius, radius, 3.0f * radius);
    map.texel_size = 2.0f * radius / float(size);
    map.faces.resize(1);
    aim_face(map.faces[0], centre - d * (2.0f * radius), d, up_for(d), proj);
    return;
  }
  // Near and far enclose every point of the scene seen from the light.
  float far_plane = glm::length(centre - light.position) + radius;
  float near_plane = std::max(far_plane * 1e-4f, 0.01f * radius);
  if (light.type == LightType::kSpot) {
    float half_angle = std::min(std::acos(std::clamp(light.cos_outer, -1.0f, 1.0f)) * 1.05f + 0.01f,
                                glm::radians(85.0f));
    glm::mat4 proj = glm::perspective(2.0f * half_angle, 1.0f, near_plane, far_plane);
    map.texel_size = 2.0f * std::tan(half_angle) / float(size);
    map.faces.resize(1);
    aim_face(map.faces[0], light.position, light.direction, up_for(light.direction), proj);
    return;
  }
  glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, near_plane, far_plane);
  map.texel_size = 2.0f / float(size);  // tan 45° = 1
  const glm::vec3 forwards[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  const glm::vec3 ups[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
  map.faces.resize(6);
  for (int f = 0; f < 6; ++f) aim_face(map.faces[f], light.position, forwards[f], ups[f], proj);
}

void plan_shadow_maps(const SceneData& scene, const std::vector<Light>& lights, int size,
                      std::vector<ShadowMap>& maps) {
  glm::vec3 lo, hi;
  scene.world_bounds(lo, hi);
  maps.resize(lights.size());
  for (size_t l = 0; l < lights.size(); ++l) plan_shadow_map(lights[l], size, lo, hi, maps[l]);
}

void adopt_shadow_plan(const ShadowMap& planned, ShadowMap& map) {
  map.type = planned.type;
  map.size = planned.size;
  map.light_position = planned.light_position;
  map.texel_size = planned.texel_size;
  map.faces.resize(planned.faces.size());
  for (size_t f = 0; f < planned.faces.size(); ++f) {
    ShadowFace& face = map.faces[f];
    face.view_projection = planned.faces[f].view_projection;
    face.forward = planned.faces[f].forward;
    face.right = planned.faces[f].right;
    face.up = planned.faces[f].up;
  }
}

ShadowMapView shadow_map_view(const ShadowMap& map) {
  ShadowMapView view;
  view.type = map.type;
  view.size = map.size;
  view.light_position = map.light_position;
  view.texel_size = map.texel_size;
  view.face_count = int(map.faces.size());
  for (int f = 0; f < view.face_count && f < 6; ++f) {
    const ShadowFace& face = map.faces[f];
    view.faces[f] = {
        face.view_projection, face.forward,
        face.right,           face.up,
        face.depth.data(),    face.tile_drawn.data(),
        face.tiles_x,         face.tile_offset.empty() ? nullptr : face.tile_offset.data()};
  }
  return view;
}

void ShadowMapSet::refresh_views() {
  views.resize(maps.size());
  for (size_t i = 0; i < maps.size(); ++i) views[i] = shadow_map_view(maps[i]);
}

}  // namespace facet
