// Shade stage: one tile of the VisibilityBuffer → the linear colour of each of its pixels.
// A pixel is shaded once per distinct triangle among its samples, at the pixel centre, and the
// colours are weighted by sample count (the MSAA average of SPEC §4); overdraw costs nothing
// here because only visible triangles are in the buffer.
#include <algorithm>
#include <glm/geometric.hpp>

#include "pipeline/stages.h"
#include "shading/lighting.h"

namespace facet {
namespace {

// Barycentrics of a pixel centre in its source triangle, perspective-correct, with their
// derivatives per pixel step (analytic, from the attribute planes: SPEC §4 LOD).
struct PixelBarycentrics {
  glm::vec3 b, db_dx, db_dy;
};

PixelBarycentrics interpolate(const TriangleSetup& t, int x, int y) {
  const double px = double(x) * kSubpixelScale + kSubpixelScale / 2;
  const double py = double(y) * kSubpixelScale + kSubpixelScale / 2;
  // Screen-space barycentrics λ_k = E_k / (2·area): linear in x and y.
  double lambda[3], sum = 0;
  for (int k = 0; k < 3; ++k) {
    lambda[k] = (double(t.a[k]) * px + double(t.b[k]) * py + double(t.c[k])) / double(t.area2);
    // A centre outside the triangle (an MSAA edge pixel) is clamped onto it: no extrapolation.
    lambda[k] = std::max(lambda[k], 0.0);
    sum += lambda[k];
  }
  // Interpolate b/w and 1/w linearly in screen space; their ratio is perspective-correct.
  glm::dvec3 num(0.0), num_dx(0.0), num_dy(0.0);
  double den = 0, den_dx = 0, den_dy = 0;
  for (int k = 0; k < 3; ++k) {
    double l = lambda[k] / sum;
    double dl_dx = double(t.a[k]) * kSubpixelScale / double(t.area2);
    double dl_dy = double(t.b[k]) * kSubpixelScale / double(t.area2);
    glm::dvec3 bw = glm::dvec3(t.source_bary[k]) * double(t.inv_w[k]);
    num += l * bw;
    num_dx += dl_dx * bw;
    num_dy += dl_dy * bw;
    den += l * t.inv_w[k];
    den_dx += dl_dx * t.inv_w[k];
    den_dy += dl_dy * t.inv_w[k];
  }
  PixelBarycentrics out;
  out.b = glm::vec3(num / den);
  // Quotient rule: d(n/d) = (n'·d - n·d') / d².
  out.db_dx = glm::vec3((num_dx * den - num * den_dx) / (den * den));
  out.db_dy = glm::vec3((num_dy * den - num * den_dy) / (den * den));
  return out;
}

glm::vec3 shade_pixel(const ShadeInputs& in, uint32_t id, int x, int y) {
  const TriangleSetup& t = (*in.triangles)[id];
  const SourceTriangle& source = (*in.sources)[t.source];
  const VertexBuffer& v = *in.vertices;
  PixelBarycentrics pb = interpolate(t, x, y);
  const uint32_t i0 = source.v[0], i1 = source.v[1], i2 = source.v[2];

  glm::vec3 position = pb.b.x * v.world[i0] + pb.b.y * v.world[i1] + pb.b.z * v.world[i2];
  glm::vec3 normal = pb.b.x * v.normal[i0] + pb.b.y * v.normal[i1] + pb.b.z * v.normal[i2];
  glm::vec2 uv = pb.b.x * v.uv[i0] + pb.b.y * v.uv[i1] + pb.b.z * v.uv[i2];
  UvGradient gradient;
  gradient.dx = pb.db_dx.x * v.uv[i0] + pb.db_dx.y * v.uv[i1] + pb.db_dx.z * v.uv[i2];
  gradient.dy = pb.db_dy.x * v.uv[i0] + pb.db_dy.y * v.uv[i1] + pb.db_dy.z * v.uv[i2];

  const Material& material = in.scene->materials[source.material];
  SurfaceSample surface = evaluate_material(material, in.scene->textures, uv, gradient, in.filter,
                                            in.anisotropy);
  surface.position = position;
  float length = glm::length(normal);
  surface.normal = length > 0.0f ? normal / length : glm::vec3(0.0f, 1.0f, 0.0f);
  // A back face (kept by cull none or front) is lit from the side the viewer sees (SPEC §4).
  if (t.back_facing) surface.normal = -surface.normal;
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
