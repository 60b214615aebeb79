// Vertex stage: object-space vertices → clip-space positions, world positions and normals.
// Receives the scene and the view; produces a VertexBuffer and the SourceTriangle list, with
// each triangle's material resolved to a scene material and its object's mirroring recorded.
#include <glm/matrix.hpp>

#include "pipeline/stages.h"

namespace facet {

void run_vertex(const SceneData& scene, const FrameView& view, VertexBuffer& vertices,
                std::vector<SourceTriangle>& triangles) {
  size_t vertex_count = 0, triangle_count = 0;
  for (const Object& object : scene.objects) {
    vertex_count += object.geometry->positions.size();
    triangle_count += object.geometry->indices.size() / 3;
  }
  vertices.clip.resize(vertex_count);
  vertices.world.resize(vertex_count);
  vertices.normal.resize(vertex_count);
  vertices.tangent.resize(vertex_count);
  vertices.uv.resize(vertex_count);
  triangles.resize(triangle_count);

  size_t v = 0, t = 0;
  for (const Object& object : scene.objects) {
    const MeshGeometry& mesh = *object.geometry;
    // Normals transform by the inverse transpose so that they stay perpendicular to the surface
    // under non-uniform scale.
    glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(object.model)));
    const glm::mat3 linear(object.model);
    bool mirrored = glm::determinant(linear) < 0.0f;
    uint32_t base = uint32_t(v);
    for (size_t i = 0; i < mesh.positions.size(); ++i, ++v) {
      glm::vec4 world = object.model * glm::vec4(mesh.positions[i], 1.0f);
      vertices.world[v] = glm::vec3(world);
      vertices.clip[v] = view.view_projection * world;
      glm::vec3 n = normal_matrix * mesh.normals[i];
      float length = glm::length(n);
      vertices.normal[v] = length > 0.0f ? n / length : n;
      vertices.uv[v] = mesh.uvs[i];
      // A tangent is a direction in the surface, so it transforms by M itself; mirroring flips
      // which side cross(N, T) falls on, hence the handedness.
      glm::vec3 t = linear * glm::vec3(mesh.tangents[i]);
      float t_length = glm::length(t);
      vertices.tangent[v] = glm::vec4(t_length > 0.0f ? t / t_length : t,
                                      mirrored ? -mesh.tangents[i].w : mesh.tangents[i].w);
    }
    for (size_t i = 0; i < mesh.indices.size() / 3; ++i, ++t) {
      SourceTriangle& tri = triangles[t];
      for (int k = 0; k < 3; ++k) tri.v[k] = base + mesh.indices[i * 3 + k];
      tri.material = uint32_t(object.materials[mesh.triangle_material[i]]);
      tri.mirrored = mirrored;
      tri.alpha_tested = scene.materials[tri.material].alpha_tested();
    }
  }
}

}  // namespace facet
