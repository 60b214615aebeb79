// The transform of one vertex (SPEC §3), shared by the CPU vertex stage (vertex.cpp) and the CUDA
// backend (core/hd.h).
#pragma once

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "core/hd.h"

namespace facet {

// An object's model matrix and what the vertex transform derives from it once per object.
struct ObjectTransform {
  glm::mat4 model{1.0f};
  glm::mat3 linear{1.0f};
  // Normals transform by the inverse transpose so that they stay perpendicular to the surface
  // under non-uniform scale.
  glm::mat3 normal_matrix{1.0f};
  bool mirrored = false;  // negative determinant: flips winding and tangent handedness
};

struct TransformedVertex {
  glm::vec4 clip;
  glm::vec3 world, normal;
  glm::vec4 tangent;
};

// The position and normal of a vertex; its tangent is left alone (transform_tangent).
FACET_HD inline TransformedVertex transform_position_normal(const ObjectTransform& o,
                                                            const glm::mat4& view_projection,
                                                            glm::vec3 position, glm::vec3 normal) {
  TransformedVertex v;
  const glm::vec4 world = o.model * glm::vec4(position, 1.0f);
  v.clip = view_projection * world;
  v.world = glm::vec3(world);
  const glm::vec3 n = o.normal_matrix * normal;
  const float length = glm::length(n);
  v.normal = length > 0.0f ? n / length : n;
  return v;
}

// A tangent is a direction in the surface, so it transforms by M itself; mirroring flips which
// side cross(N, T) falls on, hence the handedness.
FACET_HD inline glm::vec4 transform_tangent(const ObjectTransform& o, glm::vec4 tangent) {
  const glm::vec3 t = o.linear * glm::vec3(tangent);
  const float t_length = glm::length(t);
  return glm::vec4(t_length > 0.0f ? t / t_length : t, o.mirrored ? -tangent.w : tangent.w);
}

FACET_HD inline TransformedVertex transform_vertex(const ObjectTransform& o,
                                                   const glm::mat4& view_projection,
                                                   glm::vec3 position, glm::vec3 normal,
                                                   glm::vec4 tangent) {
  TransformedVertex v = transform_position_normal(o, view_projection, position, normal);
  v.tangent = transform_tangent(o, tangent);
  return v;
}

}  // namespace facet
