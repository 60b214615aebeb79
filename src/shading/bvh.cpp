// BVH builder: indexed world-space triangles → the flat node and triangle arrays of bvh.h, split
// top-down by a binned surface-area heuristic (Wald, "On fast Construction of SAH-based Bounding
// Volume Hierarchies", 2007). Invariants the traversal relies on: siblings are adjacent, every
// leaf holds 1..kBvhMaxLeafTriangles triangles, and no leaf lies deeper than kBvhMaxDepth.
#include "shading/bvh.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <limits>
#include <stdexcept>
#include <string>

namespace facet {
namespace {

// Bins across the centroids' longest axis: Wald's paper finds 16 within a few percent of the
// full sweep's tree quality, at a fraction of its cost.
constexpr int kBins = 16;
// SAH costs relative to one ray–triangle test; a box test is about as expensive.
constexpr float kTraversalCost = 1.0f;
// Boxes grow by this fraction of their largest coordinate, so that Möller–Trumbore's rounding
// near an edge (its edge vectors were rounded once more than the corners the box was taken
// from) cannot report a hit just outside the box that the traversal already culled. 8 ulps of
// the largest coordinate: invisible in the tree's quality.
constexpr float kBoxPad = 1.0f / (1 << 20);

struct Box {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};
  void grow(glm::vec3 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  // Half the surface area, which is all SAH ratios need. 0 for an empty box.
  float half_area() const {
    if (!(lo.x <= hi.x)) return 0.0f;
    glm::vec3 d = hi - lo;
    return d.x * d.y + d.y * d.z + d.z * d.x;
  }
};

bool finite(glm::vec3 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Levels a subtree of n triangles needs when every split halves it (the median fallback).
int median_levels(size_t n) {
  int levels = 1;
  for (; n > kBvhMaxLeafTriangles; n = (n + 1) / 2) ++levels;
  return levels;
}

class Builder {
 public:
  Builder(const std::vector<Box>& boxes, const std::vector<glm::vec3>& centroids,
          std::vector<uint32_t>& order, std::vector<BvhNode>& nodes, int max_depth)
      : boxes_(boxes), centroids_(centroids), order_(order), nodes_(nodes), max_depth_(max_depth) {}

  // Fills nodes_[node] from order_[begin, end), at `level` (the root is 1). Invariant, which
  // build() checks at the root: level + median_levels(end − begin) − 1 ≤ max_depth_, i.e. the
  // median fallback alone could finish this subtree within the bound.
  void build(uint32_t node, uint32_t begin, uint32_t end, int level) {
    const uint32_t n = end - begin;
    Box bounds, centroid_bounds;
    for (uint32_t i = begin; i < end; ++i) {
      bounds.grow(boxes_[order_[i]]);
      centroid_bounds.grow(centroids_[order_[i]]);
    }
    glm::vec3 magnitude = glm::max(glm::abs(bounds.lo), glm::abs(bounds.hi));
    float pad = kBoxPad * std::max({magnitude.x, magnitude.y, magnitude.z});
    nodes_[node].lo = bounds.lo - pad;
    nodes_[node].hi = bounds.hi + pad;
    if (n == 1) return make_leaf(node, begin, n);

    glm::vec3 extent = centroid_bounds.hi - centroid_bounds.lo;
    int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    float lo = centroid_bounds.lo[axis];
    // ∞ when the extent overflowed (corners near ±FLT_MAX): the scale is then 0, every centroid
    // falls in bin 0, and the median split below takes over.
    float scale = extent[axis] > 0.0f ? kBins / extent[axis] : 0.0f;
    auto bin_of = [&](uint32_t triangle) {
      int b = int((centroids_[triangle][axis] - lo) * scale);
      return std::min(std::max(b, 0), kBins - 1);
    };

    // The best split between bins: left gets bins [0, split], right the rest.
    int split = -1;
    uint32_t left_count = 0;
    float split_cost = std::numeric_limits<float>::infinity();
    if (scale > 0.0f) {
      Box bin_boxes[kBins];
      uint32_t bin_counts[kBins] = {};
      for (uint32_t i = begin; i < end; ++i) {
        int b = bin_of(order_[i]);
        bin_boxes[b].grow(boxes_[order_[i]]);
        ++bin_counts[b];
      }
      // Right-hand sums first, so that one left-to-right sweep can price every split.
      float right_cost[kBins];
      Box right;
      uint32_t right_count = 0;
      for (int b = kBins - 1; b > 0; --b) {
        right.grow(bin_boxes[b]);
        right_count += bin_counts[b];
        right_cost[b] = right.half_area() * float(right_count);
      }
      Box left;
      uint32_t count = 0;
      for (int b = 0; b < kBins - 1; ++b) {
        left.grow(bin_boxes[b]);
        count += bin_counts[b];
        if (count == 0 || count == n) continue;
        float cost = left.half_area() * float(count) + right_cost[b + 1];
        if (cost < split_cost) {
          split_cost = cost;
          split = b;
          left_count = count;
        }
      }
    }

    // A split the SAH found is taken only where it leaves its larger side enough levels.
    const bool sah_split =
        split >= 0 && level + median_levels(std::max(left_count, n - left_count)) <= max_depth_;
    if (n <= kBvhMaxLeafTriangles) {
      // A small node is split only by the SAH, when that pays: halving it instead could take its
      // leaves past max_depth_. Written so that a NaN cost (areas overflowing to ∞) keeps the
      // leaf.
      const float area = bounds.half_area();
      bool split_pays = sah_split && kTraversalCost * area + split_cost < float(n) * area;
      if (!split_pays) return make_leaf(node, begin, n);
    }

    uint32_t middle;
    if (sah_split) {
      middle = uint32_t(std::partition(order_.begin() + begin, order_.begin() + end,
                                       [&](uint32_t t) { return bin_of(t) <= split; }) -
                        order_.begin());
    } else {
      // No SAH split (every centroid in one bin), or one that would leave too few levels for
      // its larger side: split at the median, which halves the count whatever the geometry, so
      // the invariant carries to both children. Ties broken by index, to stay deterministic.
      middle = begin + n / 2;
      std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                       [&](uint32_t a, uint32_t b) {
                         float ca = centroids_[a][axis], cb = centroids_[b][axis];
                         return ca < cb || (ca == cb && a < b);
                       });
    }

    const uint32_t children = uint32_t(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[node].first_or_child = children;
    nodes_[node].count = 0;
    build(children, begin, middle, level + 1);
    build(children + 1, middle, end, level + 1);
  }

 private:
  void make_leaf(uint32_t node, uint32_t begin, uint32_t n) {
    nodes_[node].first_or_child = begin;
    nodes_[node].count = n;
  }

  const std::vector<Box>& boxes_;
  const std::vector<glm::vec3>& centroids_;
  std::vector<uint32_t>& order_;
  std::vector<BvhNode>& nodes_;
  int max_depth_;
};

}  // namespace

void Bvh::build(const glm::vec3* positions, const uint32_t* indices, size_t triangle_count,
                int max_depth) {
  if (triangle_count > 0x7fffffffu) throw std::length_error("BVH: more than 2^31 - 1 triangles");
  if (max_depth > kBvhMaxDepth) throw std::invalid_argument("BVH: max_depth above kBvhMaxDepth");
  nodes.clear();
  triangles.clear();
  triangle_ids.clear();

  // The triangles that can occlude, each with its box and centroid; the builder permutes only
  // `order`, and the triangles are gathered in its final order at the end.
  std::vector<BvhTriangle> candidates;
  std::vector<uint32_t> ids;
  std::vector<Box> boxes;
  std::vector<glm::vec3> centroids;
  candidates.reserve(triangle_count);
  ids.reserve(triangle_count);
  boxes.reserve(triangle_count);
  centroids.reserve(triangle_count);
  for (size_t i = 0; i < triangle_count; ++i) {
    glm::vec3 a = positions[indices[3 * i]], b = positions[indices[3 * i + 1]],
              c = positions[indices[3 * i + 2]];
    BvhTriangle tri = make_bvh_triangle(a, b, c);
    // Finite edges too: corners beyond ±FLT_MAX/2 can subtract to ∞. A zero cross product is a
    // zero determinant for every ray, which Möller–Trumbore rejects anyway.
    if (!finite(a) || !finite(b) || !finite(c) || !finite(tri.e1) || !finite(tri.e2)) continue;
    if (glm::cross(tri.e1, tri.e2) == glm::vec3(0.0f)) continue;
    Box box;
    box.grow(a);
    box.grow(b);
    box.grow(c);
    candidates.push_back(tri);
    ids.push_back(uint32_t(i));
    boxes.push_back(box);
    // The box's centre rather than the corners' mean: halves before adding cannot overflow.
    centroids.push_back(box.lo * 0.5f + box.hi * 0.5f);
  }
  if (candidates.empty()) return;
  // median_levels(2³¹ − 1) is 31, so only a max_depth made small for a test can fail this.
  if (median_levels(candidates.size()) > max_depth)
    throw std::invalid_argument("BVH: max_depth too small for " +
                                std::to_string(candidates.size()) + " triangles");

  std::vector<uint32_t> order(candidates.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  // A binary tree with at least one triangle per leaf has fewer than 2n nodes; reserving them
  // keeps the builder's pushes from reallocating.
  nodes.reserve(2 * candidates.size());
  nodes.emplace_back();
  Builder(boxes, centroids, order, nodes, max_depth).build(0, 0, uint32_t(order.size()), 1);
  nodes.shrink_to_fit();

  triangles.resize(order.size());
  triangle_ids.resize(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    triangles[i] = candidates[order[i]];
    triangle_ids[i] = ids[order[i]];
  }
}

}  // namespace facet
