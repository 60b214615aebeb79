// Shade stage: one tile of the VisibilityBuffer → the linear colour of each of its pixels.
// A pixel is shaded once per distinct triangle among its samples, at the pixel centre, and the
// colours are weighted by sample count (the MSAA average of SPEC §4); overdraw costs nothing
// here because only visible triangles are in the buffer.
#include <algorithm>
#include <glm/geometric.hpp>

#include "pipeline/interpolate.h"
#include "pipeline/stages.h"
#include "shading/lighting.h"

namespace facet {
namespace {

glm::vec3 shade_pixel(const ShadeInputs& in, uint32_t id, int x, int y) {
  const TriangleSetup& t = (*in.triangles)[id];
  const TriangleAttributes& attributes = (*in.attributes)[id];
  const SourceTriangle& source = (*in.sources)[attributes.source];
  const VertexBuffer& v = *in.vertices;
  const PixelBarycentrics pb = interpolate_pixel(t, attributes, x, y);
  const glm::vec3 position = interpolate_vertex(v.world, source, pb.b);
  const glm::vec3 normal = interpolate_vertex(v.normal, source, pb.b);
  const glm::vec2 uv = interpolate_vertex(v.uv, source, pb.b);
  const UvGradient gradient = uv_gradient(v, source, pb);

  const Material& material = in.scene->materials[source.material];
  SurfaceSample surface =
      evaluate_material(material, in.scene->textures, uv, gradient, in.filter, in.anisotropy);
  surface.position = position;
  float length = glm::length(normal);
  surface.normal = length > 0.0f ? normal / length : glm::vec3(0.0f, 1.0f, 0.0f);
  if (material.map_normal >= 0) {
    glm::vec3 texel = glm::vec3(sample_texture(in.scene->textures[material.map_normal], uv,
                                               gradient, in.filter, in.anisotropy));
    surface.normal = perturb_normal(surface.normal, interpolate_vertex(v.tangent, source, pb.b),
                                    texel, material.bump_multiplier);
  }
  // A back face (kept by cull none or front) is lit from the side the viewer sees (SPEC §4).
  if (attributes.back_facing) surface.normal = -surface.normal;
  glm::vec3 to_eye = in.view->eye - position;
  float eye_distance = glm::length(to_eye);
  surface.to_eye = eye_distance > 0.0f ? to_eye / eye_distance : surface.normal;
  return shade_blinn_phong(surface, in.scene->lights, in.scene->ambient, in.shadows);
}

}  // namespace

void run_shade_tile(int tile, const TileBins& bins, const ShadeInputs& in,
                    std::vector<glm::vec3>& linear) {
  const VisibilityBuffer& vis = *in.visibility;
  const int x0 = (tile % bins.tiles_x) * kTileSize, y0 = (tile / bins.tiles_x) * kTileSize;
  const int x1 = std::min(x0 + kTileSize, vis.width), y1 = std::min(y0 + kTileSize, vis.height);
  const int samples = vis.samples;
  if (bins.triangles[tile].empty()) {  // nothing drawn here: background only
    for (int y = y0; y < y1; ++y)
      std::fill_n(&linear[size_t(y) * vis.width + x0], x1 - x0, in.background);
    return;
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const uint32_t* ids = &vis.triangle[(size_t(y) * vis.width + x) * samples];
      glm::vec3 sum(0.0f);
      // Shade each distinct triangle once; samples of one triangle share its colour.
      uint32_t done[8];
      int done_count = 0;
      for (int s = 0; s < samples; ++s) {
        uint32_t id = ids[s];
        if (std::find(done, done + done_count, id) != done + done_count) continue;
        done[done_count++] = id;
        int count = int(std::count(ids + s, ids + samples, id));
        glm::vec3 colour = id == kNoTriangle ? in.background : shade_pixel(in, id, x, y);
        sum += colour * float(count);
      }
      linear[size_t(y) * vis.width + x] = sum / float(samples);
    }
  }
}

}  // namespace facet
