// Where the visibility V_i of SPEC §5 comes from, as the shade stage of either backend reads it:
// one tagged record, the same on the CPU and on CUDA, so that both shade with one function.
// Shadow maps are read the same way on both (shadow_map.h); rays are traced by Embree on the
// CPU (ray_shadows.h) and by facet's own BVH on CUDA (bvh.h), which Embree cannot run on.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>

#include "core/hd.h"
#include "shading/bvh.h"
#include "shading/shadow_map.h"

namespace facet {

class RayShadows;

// facet's own BVH over the scene's world-space triangles, with what the alpha test of a hit
// reads: the scene's uvs and indices, and each triangle's material.
struct BvhShadows {
  BvhView bvh;
  float ray_offset = 0.0f;  // shadow_ray_offset of the scene's bounds
  const glm::vec2* uvs = nullptr;
  const uint32_t* indices = nullptr;
  const uint32_t* triangle_material = nullptr;
};

struct ShadowSource {
  ShadowMode mode = ShadowMode::kOff;   // kOff: every V_i is 1
  const ShadowMapView* maps = nullptr;  // kMap: one view per light
  const RayShadows* embree = nullptr;   // kRay on the CPU
  const Light* lights = nullptr;        // kRay on the CPU: the frame's lights
  BvhShadows bvh;                       // kRay on CUDA
};

// V_i ∈ [0, 1] of light `light` at world point p with unit normal n: the 3×3 PCF of its map
// at the lookup point, or trace_ray(light, p, n) (the backend's own rays), or 1 when off.
template <class TraceRay>
FACET_HD float shadow_source_visibility(const ShadowSource& source, int light, glm::vec3 p,
                                        glm::vec3 n, TraceRay&& trace_ray) {
  if (source.mode == ShadowMode::kMap)
    return shadow_visibility(source.maps[light], shadow_lookup_point(source.maps[light], p, n));
  if (source.mode == ShadowMode::kRay) return trace_ray(light, p, n);
  return 1.0f;
}

}  // namespace facet
