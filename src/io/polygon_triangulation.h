// Triangulation of one polygonal face (OBJ `f` with more than three corners, PLY face lists):
// convex polygons become the fan from their first corner (what every exporter expects, and what
// facet always did, so such files render as before); other simple polygons are cut by ear
// clipping in their best-fit plane, so that a concave outline covers its own area and no more.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace facet {

// Concave polygons with more corners than this are fanned instead (ear clipping takes time
// quadratic in the corners): the caller warns.
constexpr size_t kMaxEarClippedCorners = 4096;

enum class Triangulation {
  kFan,         // convex, or degenerate (no area, or a plane that cannot be found): the fan
  kEarClipped,  // not convex: ear clipping
  kFanTooLarge  // not convex but over kMaxEarClippedCorners: the fan
};

// Appends n - 2 triangles, as triples of corner numbers 0..n-1 in the polygon's winding, to
// `triangles`, for the polygon whose corners are `corners[0..n)` (n >= 3), and says how.
// The plane is the Newell normal's; a polygon that is not simple (self-intersecting) is cut as
// well as ear clipping can, still into n - 2 triangles.
Triangulation triangulate_polygon(const glm::vec3* corners, size_t n,
                                  std::vector<uint32_t>& triangles);

}  // namespace facet
