// What the shade stage computes for one pixel, and the alpha test of the masked raster path, as
// functions of plain arrays: the CPU stages (shade.cpp, raster.cpp) and the CUDA kernels
// (src/cuda/) run this same source (core/hd.h) on their own copies of the frame's data.
#pragma once

#include <glm/geometric.hpp>

#include "core/hd.h"
#include "pipeline/frame_data.h"
#include "pipeline/interpolate.h"
#include "shading/lighting.h"

namespace facet {

// The frame's vertex outputs, triangles, materials, textures and lights, as pointers.
struct ShadingData {
  const glm::vec3* world = nullptr;    // VertexBuffer::world (null in depth-only passes)
  const glm::vec3* normal = nullptr;   // VertexBuffer::normal
  const glm::vec4* tangent = nullptr;  // VertexBuffer::tangent
  const glm::vec2* uv = nullptr;       // VertexBuffer::uv
  const glm::vec3* color = nullptr;    // VertexBuffer::color (null: none in the scene)
  size_t vertex_count = 0;
  const TriangleAttributes* attributes = nullptr;  // by TriangleSetup index
  const Material* materials = nullptr;
  const TextureView* textures = nullptr;
  const Light* lights = nullptr;
  int light_count = 0;
  glm::vec3 ambient{0.0f};
  glm::vec3 eye{0.0f};
  TextureFilter filter = TextureFilter::kTrilinear;
  int anisotropy = 1;
};

// SPEC §4 alpha test, once per pixel at its centre (clamped onto the triangle), like shading.
FACET_HD inline bool alpha_passes(const ShadingData& d, uint32_t id, const TriangleSetup& t, int x,
                                  int y) {
  const TriangleAttributes& attributes = d.attributes[id];
  const uint32_t* vertex = attributes.vertex;
  const bool lod = filter_uses_lod(d.filter);
  const PixelBarycentrics pb = interpolate_pixel(t, attributes, x, y, lod);
  const glm::vec2 uv = interpolate_vertex(d.uv, vertex, pb.b);
  const UvGradient gradient = lod ? uv_gradient(d.uv, vertex, pb) : UvGradient{};
  return material_alpha(d.materials[attributes.material], d.textures, uv, gradient, d.filter,
                        d.anisotropy) >= 0.5f;
}

// The linear radiance of triangle `id` seen at the centre of pixel (x, y); V_i from visibility.
template <typename Visibility>
FACET_HD glm::vec3 shade_triangle_at(const ShadingData& d, const TriangleSetup& t, uint32_t id,
                                     int x, int y, Visibility&& visibility) {
  const TriangleAttributes& attributes = d.attributes[id];
  const uint32_t* vertex = attributes.vertex;
  const bool lod = filter_uses_lod(d.filter);
  const PixelBarycentrics pb = interpolate_pixel(t, attributes, x, y, lod);
  const glm::vec3 position = interpolate_vertex(d.world, vertex, pb.b);
  const glm::vec3 normal = interpolate_vertex(d.normal, vertex, pb.b);
  const glm::vec2 uv = interpolate_vertex(d.uv, vertex, pb.b);
  const UvGradient gradient = lod ? uv_gradient(d.uv, vertex, pb) : UvGradient{};

  const Material& material = d.materials[attributes.material];
  SurfaceSample surface =
      evaluate_material(material, d.textures, uv, gradient, d.filter, d.anisotropy);
  surface.position = position;
  if (d.color) surface.albedo *= interpolate_vertex(d.color, vertex, pb.b);
  float length = glm::length(normal);
  surface.normal = length > 0.0f ? normal / length : glm::vec3(0.0f, 1.0f, 0.0f);
  if (material.map_normal >= 0) {
    glm::vec3 texel = glm::vec3(
        sample_texture(d.textures[material.map_normal], uv, gradient, d.filter, d.anisotropy));
    surface.normal = perturb_normal(surface.normal, interpolate_vertex(d.tangent, vertex, pb.b),
                                    texel, material.bump_multiplier);
  }
  // A back face (kept by cull none or front) is lit from the side the viewer sees (SPEC §4).
  if (attributes.back_facing) surface.normal = -surface.normal;
  glm::vec3 to_eye = d.eye - position;
  float eye_distance = glm::length(to_eye);
  surface.to_eye = eye_distance > 0.0f ? to_eye / eye_distance : surface.normal;
  return shade_blinn_phong(surface, d.lights, d.light_count, d.ambient, visibility);
}

// visit(id, count) for each distinct id among a pixel's `samples` sample ids (kNoTriangle
// included), in the order of first appearance, with the number of samples that hold it.
template <typename Visit>
FACET_HD void for_each_distinct_id(const uint32_t* ids, int samples, Visit&& visit) {
  uint32_t done[8];
  int done_count = 0;
  for (int s = 0; s < samples; ++s) {
    const uint32_t id = ids[s];
    bool seen = false;
    for (int k = 0; k < done_count; ++k) seen = seen || done[k] == id;
    if (seen) continue;
    done[done_count++] = id;
    int count = 0;
    for (int r = s; r < samples; ++r) count += ids[r] == id;
    visit(id, count);
  }
}

// The MSAA average of SPEC §4 for a pixel whose samples hold the triangle ids `ids`: each distinct
// triangle is shaded once, at the pixel centre, and weighted by its sample count; overdraw costs
// nothing because only visible triangles are in the visibility buffer.
template <typename Visibility>
FACET_HD glm::vec3 shade_visible_pixel(const ShadingData& d, const TriangleSetup* triangles,
                                       const uint32_t* ids, int samples, int x, int y,
                                       glm::vec3 background, Visibility&& visibility) {
  glm::vec3 sum(0.0f);
  for_each_distinct_id(ids, samples, [&](uint32_t id, int count) {
    const glm::vec3 colour =
        id == kNoTriangle ? background : shade_triangle_at(d, triangles[id], id, x, y, visibility);
    sum += colour * float(count);
  });
  return sum / float(samples);
}

}  // namespace facet
