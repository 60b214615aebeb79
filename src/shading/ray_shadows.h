// Ray-traced shadows (SPEC §5, `shadows: ray`): receives a SceneData, builds an Embree BVH over
// its world-space triangles once, and answers the visibility V_i of a shaded point with one
// occlusion ray towards the light — exact, so 0 or 1, with alpha-tested materials (SPEC §4) cut
// by an occlusion filter. Built only where Embree is (FACET_HAVE_EMBREE); elsewhere update()
// throws and validate_options refuses `ray` first.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <vector>

#include "scene/scene.h"

#ifndef FACET_HAVE_EMBREE
#define FACET_HAVE_EMBREE 0
#endif

namespace facet {

constexpr bool kRayShadowsAvailable = FACET_HAVE_EMBREE;

class RayShadows {
 public:
  RayShadows();
  ~RayShadows();
  RayShadows(const RayShadows&) = delete;
  RayShadows& operator=(const RayShadows&) = delete;

  // Makes the BVH match `scene`, building it with at most `threads` Embree threads. It is rebuilt
  // only when the scene's geometry changed since the last call: another SceneData address, or
  // another object list (mesh, model matrix, whether it is alpha-tested, triangle count,
  // visibility). Textures
  // and materials are read from `scene` at query time, so `scene` must outlive the queries that
  // follow. Returns true when it rebuilt. Throws InputError without Embree.
  bool update(const SceneData& scene, int threads);

  // 1 when nothing lies between p (lifted off the surface along its normal n) and the light,
  // else 0. Thread-safe once update() returned.
  float visibility(const Light& light, glm::vec3 p, glm::vec3 n) const;

  // The distance the ray's origin is lifted along n: scaled to the scene (see ray_shadows.cpp).
  float origin_offset() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace facet
