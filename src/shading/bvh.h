// facet's own bounding-volume hierarchy for occlusion rays (SPEC §5, `shadows: ray`), so that the
// CUDA backend can trace shadows where Embree (CPU-only) cannot. Bvh::build (bvh.cpp, host only)
// turns indexed world-space triangles into flat arrays of PODs; bvh_occluded (FACET_HD, here)
// walks a BvhView of those arrays on either side. The builder keeps every leaf within
// kBvhMaxDepth levels of the root, which is what lets the traversal use a fixed-size stack.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <vector>

#include "core/hd.h"

namespace facet {

// Few enough that a leaf's triangles are one short loop, enough that the tree stays shallow.
constexpr uint32_t kBvhMaxLeafTriangles = 4;
// Levels from the root (level 1) to the deepest leaf. The traversal defers at most one sibling
// per level it descends through, so it never holds more than kBvhMaxDepth − 1 nodes.
constexpr int kBvhMaxDepth = 60;
constexpr int kBvhStackSize = 64;
static_assert(kBvhStackSize >= kBvhMaxDepth - 1);

// count 0: an inner node, whose children are nodes[first_or_child] and nodes[first_or_child + 1].
// Otherwise a leaf of `count` triangles from triangles[first_or_child]. 32 bytes, aligned to 32
// so that no node straddles a cache line on the CPU or a 32-byte sector on the GPU.
struct alignas(32) BvhNode {
  glm::vec3 lo;
  uint32_t first_or_child;
  glm::vec3 hi;
  uint32_t count;
};
static_assert(sizeof(BvhNode) == 32);

// A triangle as Möller–Trumbore reads it: a corner and its two edges, subtracted once at build.
struct BvhTriangle {
  glm::vec3 v0, e1, e2;  // e1 = v1 − v0, e2 = v2 − v0
};

// What the traversal reads: the builder's arrays (host memory, or device copies of them).
// triangle_ids[i] is the caller's index of triangles[i], which the builder reordered.
struct BvhView {
  const BvhNode* nodes = nullptr;
  const BvhTriangle* triangles = nullptr;
  const uint32_t* triangle_ids = nullptr;
  uint32_t node_count = 0;  // 0: nothing can occlude
};

// The slab test's far distances are scaled by this before comparing, so that rounding in
// (bound − origin) · inverse never culls a box the ray touches: it is 1 + 2γ₃ rounded up (Ize,
// "Robust BVH Ray Traversal", JCGT 2013), γₙ = nε / (1 − nε) with ε = 2⁻²⁴.
constexpr float kBvhSlabWiden = 1.0f + 4.0f * std::numeric_limits<float>::epsilon();

FACET_HD inline BvhTriangle make_bvh_triangle(glm::vec3 v0, glm::vec3 v1, glm::vec3 v2) {
  return {v0, v1 - v0, v2 - v0};
}

// Möller & Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection" (1997), without culling,
// since a shadow is cast by either face. True when the ray meets the triangle at 0 < t < t_max;
// then p = (1 − u − v)·v0 + u·v1 + v·v2, Embree's convention, which the alpha test relies on.
// Edges and corners count on both triangles that share them (≥, ≤), so that a ray through a
// shared edge is stopped by one of them unless rounding puts it just outside both: unlike Embree's
// robust mode this test is not watertight. The comparisons are written so that NaN anywhere
// fails one of them, and failing means "no hit".
FACET_HD inline bool bvh_intersect_triangle(const BvhTriangle& tri, glm::vec3 origin,
                                            glm::vec3 direction, float t_max, float& t, float& u,
                                            float& v) {
  const glm::vec3 p = glm::cross(direction, tri.e2);
  const float det = glm::dot(tri.e1, p);
  if (det == 0.0f) return false;  // the ray is parallel to the plane, or the triangle degenerate
  const float inv_det = 1.0f / det;
  const glm::vec3 s = origin - tri.v0;
  u = glm::dot(s, p) * inv_det;
  if (!(u >= 0.0f && u <= 1.0f)) return false;
  const glm::vec3 q = glm::cross(s, tri.e1);
  v = glm::dot(direction, q) * inv_det;
  if (!(v >= 0.0f && u + v <= 1.0f)) return false;
  t = glm::dot(tri.e2, q) * inv_det;
  return t > 0.0f && t < t_max;
}

// Slab test of a node's box against the ray's interval (0, t_max]; on a hit, t_enter is where
// the ray enters it (for visiting the nearer child first). A zero direction component has an
// infinite inverse, so that axis either rejects the box outright (±∞ on both slabs) or, when the
// origin lies on the slab's plane, gives 0 · ∞ = NaN, which the comparisons below ignore: the
// ray then runs inside that slab's plane, and keeping the box is the conservative answer.
FACET_HD inline bool bvh_box_hit(const BvhNode& node, glm::vec3 origin, glm::vec3 inv_direction,
                                 float t_max, float& t_enter) {
  float enter = 0.0f, exit = t_max;
  for (int a = 0; a < 3; ++a) {
    float t_near = (node.lo[a] - origin[a]) * inv_direction[a];
    float t_far = (node.hi[a] - origin[a]) * inv_direction[a];
    if (t_near > t_far) {
      const float swap = t_near;
      t_near = t_far;
      t_far = swap;
    }
    t_far *= kBvhSlabWiden;
    if (t_near > enter) enter = t_near;
    if (t_far < exit) exit = t_far;
  }
  t_enter = enter;
  return enter <= exit;
}

FACET_HD inline bool bvh_finite(glm::vec3 x) {
  constexpr float kLargest = std::numeric_limits<float>::max();
  // Both bounds compared: NaN fails either comparison, +∞ and −∞ fail one each.
  return (x.x <= kLargest && x.x >= -kLargest) && (x.y <= kLargest && x.y >= -kLargest) &&
         (x.z <= kLargest && x.z >= -kLargest);
}

// Any-hit occlusion query: true when some triangle meets the ray origin + t·direction at
// 0 < t < t_max (t in units of |direction|; t_max may be +∞) and accept(id, u, v) returns true
// for it, where id is the caller's triangle index given to Bvh::build and (u, v) the hit's
// barycentrics as above. accept is called once per candidate hit, not nearest first, so it may
// see hits farther along than the one that ends the search; it is how the caller cuts
// alpha-tested triangles (SPEC §4). A non-finite origin or direction, a zero direction, or a
// t_max that is not > 0 meets nothing.
template <typename Accept>
FACET_HD bool bvh_occluded(const BvhView& bvh, glm::vec3 origin, glm::vec3 direction, float t_max,
                           Accept&& accept) {
  if (bvh.node_count == 0 || !(t_max > 0.0f)) return false;
  if (!bvh_finite(origin) || !bvh_finite(direction)) return false;
  if (direction.x == 0.0f && direction.y == 0.0f && direction.z == 0.0f) return false;
  const glm::vec3 inv_direction(1.0f / direction.x, 1.0f / direction.y, 1.0f / direction.z);
  const float box_t_max = t_max * kBvhSlabWiden;
  float t_enter;
  if (!bvh_box_hit(bvh.nodes[0], origin, inv_direction, box_t_max, t_enter)) return false;

  uint32_t stack[kBvhStackSize];
  int stack_size = 0;
  uint32_t index = 0;
  for (;;) {
    const BvhNode& node = bvh.nodes[index];
    if (node.count == 0) {
      // (Not near/far: <windows.h> defines both as macros.)
      uint32_t closer = node.first_or_child, farther = closer + 1;
      float t_closer, t_farther;
      const bool hit_closer =
          bvh_box_hit(bvh.nodes[closer], origin, inv_direction, box_t_max, t_closer);
      const bool hit_farther =
          bvh_box_hit(bvh.nodes[farther], origin, inv_direction, box_t_max, t_farther);
      if (hit_closer && hit_farther) {
        // Nearer first: an occluder close to the origin ends the search soonest.
        if (t_farther < t_closer) {
          const uint32_t swap = closer;
          closer = farther;
          farther = swap;
        }
        // Unreachable within kBvhMaxDepth (see above); the check keeps a malformed view from
        // writing past the stack.
        if (stack_size < kBvhStackSize) stack[stack_size++] = farther;
        index = closer;
        continue;
      }
      if (hit_closer || hit_farther) {
        index = hit_closer ? closer : farther;
        continue;
      }
    } else {
      const uint32_t end = node.first_or_child + node.count;
      for (uint32_t i = node.first_or_child; i < end; ++i) {
        float t, u, v;
        if (bvh_intersect_triangle(bvh.triangles[i], origin, direction, t_max, t, u, v) &&
            accept(bvh.triangle_ids[i], u, v))
          return true;
      }
    }
    if (stack_size == 0) return false;
    index = stack[--stack_size];
  }
}

// The host-side builder: binned SAH (bvh.cpp). The vectors are the arrays a BvhView points into;
// a device backend copies them as they are.
class Bvh {
 public:
  // Builds over triangle_count triangles, triangle i being positions[indices[3i + 0..2]] (world
  // space; every index must be in range). Triangles of zero area or with a non-finite corner can
  // occlude nothing and are left out. Deterministic: the same input gives the same arrays.
  // Throws std::length_error above 2³¹ − 1 triangles (node indices are 32-bit).
  // max_depth caps the levels below kBvhMaxDepth, which only tests of the depth guarantee need;
  // std::invalid_argument when it exceeds kBvhMaxDepth or is too small for even halving splits
  // to reach leaves of kBvhMaxLeafTriangles.
  void build(const glm::vec3* positions, const uint32_t* indices, size_t triangle_count,
             int max_depth = kBvhMaxDepth);

  BvhView view() const {
    return {nodes.data(), triangles.data(), triangle_ids.data(), uint32_t(nodes.size())};
  }

  std::vector<BvhNode> nodes;  // nodes[0] is the root
  std::vector<BvhTriangle> triangles;
  std::vector<uint32_t> triangle_ids;  // per triangles[i]: its index in the build's input
};

}  // namespace facet
