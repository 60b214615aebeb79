// Vertex stage: object-space vertices → clip-space positions, world positions and normals.
// Receives the scene and the view; produces a VertexBuffer and the SourceTriangle list, with
// each triangle's material resolved to a scene material and its object's mirroring recorded.
#include <glm/matrix.hpp>

#include "parallel/parallel_for.h"
#include "pipeline/stages.h"

namespace facet {
namespace {

// Whole-object frustum culling: true when all eight corners of the object's bounding box lie
// outside one clip plane, so none of its triangles can reach the image (or the shadow face).
bool outside_view(const Object& object, const glm::mat4& view_projection) {
  const MeshGeometry& mesh = *object.geometry;
  if (mesh.positions.empty()) return true;
  const glm::mat4 m = view_projection * object.model;
  glm::vec4 corner[8];
  for (int c = 0; c < 8; ++c) {
    glm::vec3 p{c & 1 ? mesh.bounds_max.x : mesh.bounds_min.x,
                c & 2 ? mesh.bounds_max.y : mesh.bounds_min.y,
                c & 4 ? mesh.bounds_max.z : mesh.bounds_min.z};
    corner[c] = m * glm::vec4(p, 1.0f);
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      bool all_outside = true;
      for (const glm::vec4& c : corner) all_outside = all_outside && sign * c[axis] > c.w;
      if (all_outside) return true;
    }
  }
  return false;
}

}  // namespace

ObjectTransform object_transform(const glm::mat4& model) {
  ObjectTransform o;
  o.model = model;
  o.linear = glm::mat3(model);
  o.normal_matrix = glm::transpose(glm::inverse(o.linear));
  o.mirrored = glm::determinant(o.linear) < 0.0f;
  return o;
}

void run_vertex(const SceneData& scene, const FrameView& view, int threads, VertexBuffer& vertices,
                std::vector<SourceTriangle>& triangles) {
  // Each object's vertices and triangles start where the previous object's end; the work is cut
  // into blocks of at most kBlock vertices or triangles so that large meshes spread over threads.
  constexpr size_t kBlock = 16384;
  std::vector<VertexBlock>& blocks = vertices.blocks;
  blocks.clear();
  size_t vertex_count = 0, triangle_count = 0;
  vertices.object_first_triangle.clear();
  for (const Object& object : scene.objects) {
    vertices.object_first_triangle.push_back(uint32_t(triangle_count));
    if (!object.visible || outside_view(object, view.view_projection)) continue;
    const size_t nv = object.geometry->positions.size(), nt = object.geometry->indices.size() / 3;
    for (size_t b = 0; b < nv; b += kBlock)
      blocks.push_back({&object, vertex_count, triangle_count, b, std::min(nv, b + kBlock), true});
    for (size_t b = 0; b < nt; b += kBlock)
      blocks.push_back({&object, vertex_count, triangle_count, b, std::min(nt, b + kBlock), false});
    vertex_count += nv;
    triangle_count += nt;
  }
  vertices.clip.resize(vertex_count);
  vertices.uv.resize(vertex_count);
  const bool colored = !view.depth_only && scene.has_vertex_colors();
  vertices.color.resize(colored ? vertex_count : 0);
  // Only normal maps read tangents: without one they would be a third of the stage's traffic.
  const bool tangents = !view.depth_only && scene.has_normal_maps();
  vertices.tangent.resize(tangents ? vertex_count : 0);
  if (!view.depth_only) {
    vertices.world.resize(vertex_count);
    vertices.normal.resize(vertex_count);
  }
  triangles.resize(triangle_count);

  parallel_for(int(blocks.size()), threads, [&](int index) {
    const VertexBlock& block = blocks[index];
    const Object& object = *block.object;
    const MeshGeometry& mesh = *object.geometry;
    const ObjectTransform transform = object_transform(object.model);
    if (!block.vertices) {
      for (size_t i = block.begin; i < block.end; ++i) {
        SourceTriangle& tri = triangles[block.triangle_base + i];
        for (int k = 0; k < 3; ++k)
          tri.v[k] = uint32_t(block.vertex_base + mesh.indices[i * 3 + k]);
        tri.material = uint32_t(object.materials[mesh.triangle_material[i]]);
        tri.mirrored = transform.mirrored;
        tri.alpha_tested = scene.materials[tri.material].alpha_tested();
      }
      return;
    }
    for (size_t i = block.begin; i < block.end; ++i) {
      const size_t v = block.vertex_base + i;
      vertices.uv[v] = mesh.uvs[i];
      if (colored) vertices.color[v] = mesh.colors.empty() ? glm::vec3(1.0f) : mesh.colors[i];
      if (view.depth_only) {
        vertices.clip[v] =
            view.view_projection * (object.model * glm::vec4(mesh.positions[i], 1.0f));
        continue;
      }
      const TransformedVertex out = transform_position_normal(transform, view.view_projection,
                                                              mesh.positions[i], mesh.normals[i]);
      vertices.clip[v] = out.clip;
      vertices.world[v] = out.world;
      vertices.normal[v] = out.normal;
      if (tangents) vertices.tangent[v] = transform_tangent(transform, mesh.tangents[i]);
    }
  });
}

}  // namespace facet
