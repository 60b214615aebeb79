#include "io/polygon_triangulation.h"

#include <cmath>

namespace facet {
namespace {

struct Point {
  double x, y;
};

// Twice the signed area of (a, b, c): > 0 when they turn counter-clockwise.
double turn(const Point& a, const Point& b, const Point& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Whether p lies in the closed triangle (a, b, c), which turns counter-clockwise.
bool in_triangle(const Point& p, const Point& a, const Point& b, const Point& c) {
  return turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0;
}

void fan(size_t n, std::vector<uint32_t>& triangles) {
  for (size_t i = 1; i + 1 < n; ++i)
    triangles.insert(triangles.end(), {0u, uint32_t(i), uint32_t(i + 1)});
}

// Ear clipping (Meisters' two-ears theorem: every simple polygon of more than three corners has
// an ear, a convex corner whose triangle with its neighbours holds no other corner). Only
// reflex corners can lie in an ear's triangle, so only they are tested. O(n²) worst case.
void clip_ears(const std::vector<Point>& p, std::vector<uint32_t>& triangles) {
  const size_t n = p.size();
  std::vector<uint32_t> prev(n), next(n);
  for (size_t i = 0; i < n; ++i) {
    prev[i] = uint32_t((i + n - 1) % n);
    next[i] = uint32_t((i + 1) % n);
  }
  std::vector<char> reflex(n);
  auto update_reflex = [&](uint32_t i) { reflex[i] = turn(p[prev[i]], p[i], p[next[i]]) <= 0; };
  for (uint32_t i = 0; i < n; ++i) update_reflex(i);
  auto is_ear = [&](uint32_t i) {
    if (reflex[i]) return false;
    const uint32_t a = prev[i], c = next[i];
    for (uint32_t j = next[c]; j != a; j = next[j]) {
      if (!reflex[j]) continue;
      // A corner at the same place as one of the ear's (a polygon touching itself) is not in it.
      const Point& q = p[j];
      const auto same = [&q](const Point& r) { return q.x == r.x && q.y == r.y; };
      if (!same(p[a]) && !same(p[i]) && !same(p[c]) && in_triangle(q, p[a], p[i], p[c]))
        return false;
    }
    return true;
  };
  uint32_t corner = 0;
  for (size_t left = n; left > 3; --left) {
    // Walk once round what is left for an ear; a polygon that is not simple may have none,
    // and then its first convex corner (or any) is cut, so the walk always ends.
    uint32_t ear = corner, fallback = UINT32_MAX;
    for (size_t tried = 0; tried < left; ++tried, ear = next[ear]) {
      if (is_ear(ear)) break;
      if (fallback == UINT32_MAX && !reflex[ear]) fallback = ear;
    }
    if (!is_ear(ear)) ear = fallback != UINT32_MAX ? fallback : corner;
    const uint32_t a = prev[ear], c = next[ear];
    triangles.insert(triangles.end(), {a, ear, c});
    next[a] = c;
    prev[c] = a;
    update_reflex(a);
    update_reflex(c);
    corner = c;
  }
  triangles.insert(triangles.end(), {prev[corner], corner, next[corner]});
}

}  // namespace

Triangulation triangulate_fan(const FanFace& face, MeshFile& model, FanScratch& scratch) {
  const MeshCorner* fan = &model.corners[face.first_corner];
  // The fan holds the corners in order: c0, c1, then each triangle's third.
  scratch.polygon.assign({fan[0], fan[1]});
  for (uint32_t t = 0; t + 2 < face.corners; ++t) scratch.polygon.push_back(fan[t * 3 + 2]);
  scratch.points.clear();
  for (const MeshCorner& corner : scratch.polygon)
    scratch.points.push_back(model.positions[size_t(corner.position)]);
  scratch.triangles.clear();
  const Triangulation how =
      triangulate_polygon(scratch.points.data(), scratch.points.size(), scratch.triangles);
  if (how == Triangulation::kEarClipped)
    for (size_t i = 0; i < scratch.triangles.size(); ++i)
      model.corners[face.first_corner + i] = scratch.polygon[scratch.triangles[i]];
  return how;
}

Triangulation triangulate_polygon(const glm::vec3* corners, size_t n,
                                  std::vector<uint32_t>& triangles) {
  if (n == 3) {
    triangles.insert(triangles.end(), {0u, 1u, 2u});
    return Triangulation::kFan;
  }
  // Newell's normal: the area vector of the polygon, exact for planar ones and the best-fit
  // plane's normal for the rest.
  double normal[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 &a = corners[i], &b = corners[(i + 1) % n];
    normal[0] += (double(a.y) - b.y) * (double(a.z) + b.z);
    normal[1] += (double(a.z) - b.z) * (double(a.x) + b.x);
    normal[2] += (double(a.x) - b.x) * (double(a.y) + b.y);
  }
  // Drop the normal's largest axis; swap the other two where that axis points away, so the
  // projected polygon turns counter-clockwise (its area is positive).
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(normal[k]) > std::abs(normal[axis])) axis = k;
  if (!(std::abs(normal[axis]) > 0)) {
    fan(n, triangles);
    return Triangulation::kFan;
  }
  int u = (axis + 1) % 3, v = (axis + 2) % 3;
  if (normal[axis] < 0) std::swap(u, v);
  std::vector<Point> points(n);
  for (size_t i = 0; i < n; ++i) points[i] = {corners[i][u], corners[i][v]};
  bool convex = true;
  for (size_t i = 0; i < n && convex; ++i)
    convex = turn(points[(i + n - 1) % n], points[i], points[(i + 1) % n]) >= 0;
  if (convex) {
    fan(n, triangles);
    return Triangulation::kFan;
  }
  if (n > kMaxEarClippedCorners) {
    fan(n, triangles);
    return Triangulation::kFanTooLarge;
  }
  clip_ears(points, triangles);
  return Triangulation::kEarClipped;
}

}  // namespace facet
