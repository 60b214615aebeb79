// Attribute interpolation at a pixel centre, shared by the shade stage and the masked raster
// path of alpha-tested triangles: perspective-correct barycentrics in the source triangle and
// their analytic derivatives per pixel (SPEC §4: "analytic per-pixel derivatives").
#pragma once

#include <glm/vec3.hpp>

#include "pipeline/frame_data.h"
#include "shading/sampling.h"

namespace facet {

// Barycentrics of a pixel centre in its source triangle, with their derivatives per pixel step.
// A centre outside the triangle (an MSAA edge pixel) is clamped onto it: no extrapolation.
struct PixelBarycentrics {
  glm::vec3 b, db_dx, db_dy;
};
PixelBarycentrics interpolate_pixel(const TriangleSetup& t, const TriangleAttributes& attributes,
                                    int x, int y);

template <typename T>
T interpolate_vertex(const std::vector<T>& attribute, const SourceTriangle& source, glm::vec3 b) {
  return b.x * attribute[source.v[0]] + b.y * attribute[source.v[1]] + b.z * attribute[source.v[2]];
}

// ∂uv/∂x and ∂uv/∂y at the pixel, for texture LOD.
UvGradient uv_gradient(const VertexBuffer& vertices, const SourceTriangle& source,
                       const PixelBarycentrics& pb);

}  // namespace facet
