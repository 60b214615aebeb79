// Attribute interpolation at a pixel centre, shared by the shade stage, the masked raster path
// of alpha-tested triangles and the CUDA backend (core/hd.h): perspective-correct barycentrics
// in the source triangle and their analytic derivatives per pixel (SPEC §4: "analytic per-pixel
// derivatives").
#pragma once

#include <algorithm>
#include <glm/vec3.hpp>

#include "core/hd.h"
#include "pipeline/frame_data.h"
#include "shading/sampling.h"

namespace facet {

// Barycentrics of a pixel centre in its source triangle, with their derivatives per pixel step.
// A centre outside the triangle (an MSAA edge pixel) is clamped onto it: no extrapolation.
struct PixelBarycentrics {
  glm::vec3 b, db_dx, db_dy;
};
// `derivatives` false leaves db_dx and db_dy zero: only texture LOD (trilinear, anisotropic)
// reads them, and they are a third of the work.
FACET_HD inline PixelBarycentrics interpolate_pixel(const TriangleSetup& t,
                                                    const TriangleAttributes& attributes, int x,
                                                    int y, bool derivatives = true) {
  // One division per pixel for the area and one for the sum; the rest are products.
  const double inv_area2 = 1.0 / double(attributes.area2);
  const float* inv_w = attributes.inv_w;
  const double px = double(x) * kSubpixelScale + kSubpixelScale / 2;
  const double py = double(y) * kSubpixelScale + kSubpixelScale / 2;
  // Screen-space barycentrics λ_k = E_k / (2·area): linear in x and y.
  double lambda[3], sum = 0;
  for (int k = 0; k < 3; ++k) {
    lambda[k] =
        (double(t.a[k]) * px + double(t.b[k]) * py + double(edge_constant(t, k))) * inv_area2;
    lambda[k] = std::max(lambda[k], 0.0);
    sum += lambda[k];
  }
  const double inv_sum = 1.0 / sum;
  // Interpolate b/w and 1/w linearly in screen space; their ratio is perspective-correct.
  glm::dvec3 num(0.0), bw[3];
  double den = 0;
  for (int k = 0; k < 3; ++k) {
    double l = lambda[k] * inv_sum;
    bw[k] = glm::dvec3(attributes.source_bary[k]) * double(inv_w[k]);
    num += l * bw[k];
    den += l * inv_w[k];
  }
  const double inv_den = 1.0 / den;
  PixelBarycentrics out;
  out.b = glm::vec3(num * inv_den);
  out.db_dx = out.db_dy = glm::vec3(0.0f);
  if (!derivatives) return out;
  glm::dvec3 num_dx(0.0), num_dy(0.0);
  double den_dx = 0, den_dy = 0;
  for (int k = 0; k < 3; ++k) {
    double dl_dx = double(t.a[k]) * kSubpixelScale * inv_area2;
    double dl_dy = double(t.b[k]) * kSubpixelScale * inv_area2;
    num_dx += dl_dx * bw[k];
    num_dy += dl_dy * bw[k];
    den_dx += dl_dx * inv_w[k];
    den_dy += dl_dy * inv_w[k];
  }
  const double inv_den2 = inv_den * inv_den;
  // Quotient rule: d(n/d) = (n'·d - n·d') / d².
  out.db_dx = glm::vec3((num_dx * den - num * den_dx) * inv_den2);
  out.db_dy = glm::vec3((num_dy * den - num * den_dy) * inv_den2);
  return out;
}

// b0·a[v0] + b1·a[v1] + b2·a[v2] over the triangle's vertices (TriangleAttributes::vertex).
template <typename T>
FACET_HD T interpolate_vertex(const T* attribute, const uint32_t vertex[3], glm::vec3 b) {
  return b.x * attribute[vertex[0]] + b.y * attribute[vertex[1]] + b.z * attribute[vertex[2]];
}

// ∂uv/∂x and ∂uv/∂y at the pixel, for texture LOD.
FACET_HD inline UvGradient uv_gradient(const glm::vec2* uv, const uint32_t vertex[3],
                                       const PixelBarycentrics& pb) {
  return {interpolate_vertex(uv, vertex, pb.db_dx), interpolate_vertex(uv, vertex, pb.db_dy)};
}

}  // namespace facet
