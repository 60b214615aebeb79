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

ShadowFace face_looking(glm::vec3 eye, glm::vec3 forward, glm::vec3 up, const glm::mat4& proj) {
  ShadowFace face;
  face.forward = forward;
  face.right = glm::normalize(glm::cross(forward, up));
  face.up = glm::cross(face.right, forward);
  face.view_projection = proj * glm::lookAt(eye, eye + forward, up);
  return face;
}

// Depth of p in a face and its texel position (x right, y down, in texels); false when p is
// outside the face's frustum depth range, or so far off the map (or NaN: a broken coordinate)
// that its texel would not fit an int — a point off the map is lit either way. x and y are
// always set, to 0 when false.
bool project(const ShadowFace& face, int size, glm::vec3 p, float& x, float& y, float& depth) {
  x = y = 0.0f;
  depth = 1.0f;
  glm::vec4 c = face.view_projection * glm::vec4(p, 1.0f);
  if (!(c.w > 0.0f)) return false;
  float inv_w = 1.0f / c.w;
  const float px = (c.x * inv_w * 0.5f + 0.5f) * float(size);
  const float py = (0.5f - c.y * inv_w * 0.5f) * float(size);
  constexpr float kFarOff = 1 << 30;  // texels; the map has at most 16384 on a side
  if (!(std::abs(px) < kFarOff && std::abs(py) < kFarOff)) return false;
  x = px;
  y = py;
  depth = c.z * inv_w * 0.5f + 0.5f;
  return depth <= 1.0f;
}

// 1 when the texel (i, j) of the face holds nothing nearer than `depth`; taps off the map see
// no occluder.
float lit(const ShadowFace& face, int size, int i, int j, float depth) {
  if (i < 0 || j < 0 || i >= size || j >= size) return 1.0f;
  if (!face.tile_drawn[size_t(j / kShadowTile) * face.tiles_x + i / kShadowTile]) return 1.0f;
  return face.depth[size_t(j) * size + i] >= depth ? 1.0f : 0.0f;
}

int cube_face_of(glm::vec3 d) {
  glm::vec3 a = glm::abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0f ? 0 : 1;
  if (a.y >= a.z) return d.y >= 0.0f ? 2 : 3;
  return d.z >= 0.0f ? 4 : 5;
}

}  // namespace

ShadowMap plan_shadow_map(const Light& light, int size, glm::vec3 lo, glm::vec3 hi) {
  ShadowMap map;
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
    map.faces.push_back(face_looking(centre - d * (2.0f * radius), d, up_for(d), proj));
    return map;
  }
  // Near and far enclose every point of the scene seen from the light.
  float far_plane = glm::length(centre - light.position) + radius;
  float near_plane = std::max(far_plane * 1e-4f, 0.01f * radius);
  if (light.type == LightType::kSpot) {
    float half_angle = std::min(std::acos(std::clamp(light.cos_outer, -1.0f, 1.0f)) * 1.05f + 0.01f,
                                glm::radians(85.0f));
    glm::mat4 proj = glm::perspective(2.0f * half_angle, 1.0f, near_plane, far_plane);
    map.texel_size = 2.0f * std::tan(half_angle) / float(size);
    map.faces.push_back(
        face_looking(light.position, light.direction, up_for(light.direction), proj));
    return map;
  }
  glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, near_plane, far_plane);
  map.texel_size = 2.0f / float(size);  // tan 45° = 1
  const glm::vec3 forwards[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  const glm::vec3 ups[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
  for (int f = 0; f < 6; ++f)
    map.faces.push_back(face_looking(light.position, forwards[f], ups[f], proj));
  return map;
}

glm::vec3 shadow_lookup_point(const ShadowMap& map, glm::vec3 p, glm::vec3 n) {
  glm::vec3 l;
  float texel = map.texel_size;
  if (map.type == LightType::kDirectional) {
    l = -map.faces[0].forward;
  } else {
    glm::vec3 d = map.light_position - p;
    float distance = glm::length(d);
    if (!(distance > 0.0f)) return p;
    l = d / distance;
    texel *= distance;
  }
  float cos_angle = std::clamp(glm::dot(n, l), -1.0f, 1.0f);
  float sin_angle = std::sqrt(1.0f - cos_angle * cos_angle);
  return p + n * (kShadowNormalOffset * texel * sin_angle);
}

float shadow_visibility(const ShadowMap& map, glm::vec3 p) {
  const int size = map.size;
  if (map.type != LightType::kPoint) {
    float x, y, depth;
    if (!project(map.faces[0], size, p, x, y, depth)) return 1.0f;
    int i = int(std::floor(x)), j = int(std::floor(y));
    float sum = 0.0f;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) sum += lit(map.faces[0], size, i + di, j + dj, depth);
    return sum / 9.0f;
  }
  // Cube: find p's texel on its face, then send each tap along the face's axes as a direction
  // from the light, so a tap beyond the face's edge lands on the neighbouring face.
  glm::vec3 d = p - map.light_position;
  const int home_index = cube_face_of(d);
  const ShadowFace& home = map.faces[home_index];
  float home_x, home_y, home_depth;
  if (!project(home, size, p, home_x, home_y, home_depth)) return 1.0f;
  const int ci = int(std::floor(home_x)), cj = int(std::floor(home_y));
  const float texel = 2.0f / float(size);
  float sum = 0.0f;
  for (int dj = -1; dj <= 1; ++dj) {
    for (int di = -1; di <= 1; ++di) {
      int i = ci + di, j = cj + dj;
      if (i >= 0 && j >= 0 && i < size && j < size) {
        sum += lit(home, size, i, j, home_depth);
        continue;
      }
      // The tap lies beyond the face's edge: send the tap texel's centre as a direction from
      // the light, find the face it lands on, and compare p's depth in that face there.
      float ts = (float(i) + 0.5f) * texel - 1.0f, tt = (float(j) + 0.5f) * texel - 1.0f;
      glm::vec3 tap = home.forward + ts * home.right - tt * home.up;
      const ShadowFace& face = map.faces[cube_face_of(tap)];
      float x, y, depth, tx, ty, unused;
      if (!project(face, size, p, x, y, depth)) {
        sum += 1.0f;
        continue;
      }
      project(face, size, map.light_position + tap, tx, ty, unused);
      sum += lit(face, size, std::clamp(int(std::floor(tx)), 0, size - 1),
                 std::clamp(int(std::floor(ty)), 0, size - 1), depth);
    }
  }
  return sum / 9.0f;
}

}  // namespace facet
