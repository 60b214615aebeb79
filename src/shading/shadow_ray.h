// The occlusion ray of `shadows: ray` (SPEC §5) for one light and shaded point, shared by the
// Embree path (ray_shadows.cpp) and the CUDA backend's own BVH (shading/bvh.h, src/cuda/).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "core/hd.h"
#include "scene/scene.h"
#include "shading/lighting.h"

namespace facet {

// The ray's origin is lifted off the surface by kShadowRayOffsetScale × the scene's size (the
// larger of its bounding-box diagonal and its largest coordinate). The shaded point comes from
// interpolated float attributes, so it lies off its triangle's plane by a few ulps of its
// coordinates (~1e-7 relative); 1e-4 clears that a thousandfold while staying far below any
// feature a shadow should keep (1 mm on a 10 m scene). Scaling by the largest coordinate too
// keeps the margin above the ulp of a small scene placed far from the origin.
constexpr float kShadowRayOffsetScale = 1e-4f;
// Point and spot rays stop this fraction short of the light, so that a surface through the light's
// own position (a light placed on a wall) does not count as lying between p and the light.
constexpr float kShadowRayFarShrink = 1e-4f;

inline float shadow_ray_offset(glm::vec3 lo, glm::vec3 hi) {
  const float largest = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                  std::abs(hi.y), std::abs(hi.z)});
  const float offset = kShadowRayOffsetScale * std::max(glm::length(hi - lo), largest);
  return offset > 0.0f ? offset : kShadowRayOffsetScale;
}

struct ShadowRay {
  glm::vec3 origin, direction;  // direction unit length
  float t_max;                  // +inf for a directional light
};

// The ray from p (lifted by `offset` along its normal n) towards the light; false when there is
// none to trace (p at the light itself), which counts as lit.
FACET_HD inline bool shadow_ray(const Light& light, glm::vec3 p, glm::vec3 n, float offset,
                                ShadowRay& ray) {
  ray.origin = p + offset * n;
  if (light.type == LightType::kDirectional) {
    ray.direction = -light.direction;
    ray.t_max = INFINITY;
    return true;
  }
  const glm::vec3 to_light = light.position - ray.origin;
  const float distance = std::sqrt(glm::dot(to_light, to_light));
  if (!(distance > 0.0f)) return false;
  ray.direction = to_light / distance;
  ray.t_max = distance * (1.0f - kShadowRayFarShrink);
  return true;
}

// Whether a ray's hit at barycentrics (u, v) — weights of corners 1 and 2 — on a triangle with
// corner uvs uv0..uv2 blocks light: alpha-tested materials are cut where alpha < 0.5 (SPEC §4),
// sampled bilinearly on level 0, since a shadow ray has no pixel footprint to choose a mip level
// from and bilinear keeps the cut edge where the main pass's magnified texture puts it.
FACET_HD inline bool shadow_hit_opaque(const Material& material, const TextureView* textures,
                                       glm::vec2 uv0, glm::vec2 uv1, glm::vec2 uv2, float u,
                                       float v) {
  if (!material.alpha_tested()) return true;
  const glm::vec2 uv = (1.0f - u - v) * uv0 + u * uv1 + v * uv2;
  return !(material_alpha(material, textures, uv, UvGradient{}, TextureFilter::kBilinear, 1) <
           0.5f);
}

}  // namespace facet
