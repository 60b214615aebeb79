// Triangulation of one polygonal face (OBJ `f` with more than three corners, PLY face lists):
// convex polygons become the fan from their first corner (what every exporter expects, and what
// facet always did, so such files render as before); other simple polygons are cut by ear
// clipping in their best-fit plane, so that a concave outline covers its own area and no more.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "io/mesh_file.h"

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

// A face the loaders wrote as its fan (c0 c1 c2) (c0 c2 c3) … while reading (a face may come
// before the vertices it names): where the fan is not triangulate_polygon's answer, those same
// n - 2 triangles' slots are rewritten with it, so counts and materials stay as they are.
struct FanFace {
  size_t first_corner;  // of its first triangle, in MeshFile::corners
  uint32_t corners;     // n > 3
  int where;            // for the caller's message: a line or an element number
};
// Scratch kept between faces, so that a file of many quads allocates once.
struct FanScratch {
  std::vector<MeshCorner> polygon;
  std::vector<glm::vec3> points;
  std::vector<uint32_t> triangles;
};
Triangulation triangulate_fan(const FanFace& face, MeshFile& model, FanScratch& scratch);

}  // namespace facet
