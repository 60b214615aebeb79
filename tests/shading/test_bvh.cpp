// facet's own BVH (shading/bvh.h), which the CUDA backend traces instead of Embree: every query
// against a brute-force loop over all triangles with the same Möller–Trumbore test (exact: the
// tree may only skip what cannot be hit), the triangle test itself against hand-computed hits and
// a double-precision reference, the accept callback's ids and barycentrics, t_max, zero and NaN
// directions, the builder's structural invariants (depth bound included), and real meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/common.hpp>
#include <glm/vector_relational.hpp>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "scene/scene_loader.h"
#include "shading/bvh.h"
#include "support/test_support.h"

namespace facet {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Uniform floats from the raw mt19937 stream: std::uniform_real_distribution is
// implementation-defined, and these soups should be the same on every standard library.
class Random {
 public:
  explicit Random(uint32_t seed) : engine_(seed) {}
  float uniform() { return float(engine_() >> 8) * (1.0f / (1 << 24)); }  // [0, 1)
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  glm::vec3 in_box(glm::vec3 lo, glm::vec3 hi) {
    return {uniform(lo.x, hi.x), uniform(lo.y, hi.y), uniform(lo.z, hi.z)};
  }
  // A direction uniform on the sphere, by rejection from the cube.
  glm::vec3 direction() {
    for (;;) {
      glm::vec3 d = in_box(glm::vec3(-1), glm::vec3(1));
      float l2 = glm::dot(d, d);
      if (l2 > 1e-4f && l2 <= 1.0f) return d / std::sqrt(l2);
    }
  }
  uint32_t below(uint32_t n) { return engine_() % n; }

 private:
  std::mt19937 engine_;
};

struct Soup {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  size_t triangle_count() const { return indices.size() / 3; }
  void add(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    for (glm::vec3 p : {a, b, c}) {
      indices.push_back(uint32_t(positions.size()));
      positions.push_back(p);
    }
  }
  glm::vec3 corner(size_t triangle, int k) const { return positions[indices[3 * triangle + k]]; }
  void bounds(glm::vec3& lo, glm::vec3& hi) const {
    lo = glm::vec3(kInf);
    hi = glm::vec3(-kInf);
    for (glm::vec3 p : positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
};

Bvh build(const Soup& soup) {
  Bvh bvh;
  bvh.build(soup.positions.data(), soup.indices.data(), soup.triangle_count());
  return bvh;
}

// Small triangles of assorted sizes scattered through [-1, 1]³, overlapping freely.
Soup uniform_soup(uint32_t seed, int count) {
  Random random(seed);
  Soup soup;
  for (int i = 0; i < count; ++i) {
    glm::vec3 c = random.in_box(glm::vec3(-1), glm::vec3(1));
    float size = random.uniform(0.01f, 0.2f);
    soup.add(c + size * random.direction(), c + size * random.direction(),
             c + size * random.direction());
  }
  return soup;
}

// Long thin slivers (length ~1, width ~1e-3): boxes far larger than the triangles in them.
Soup sliver_soup(uint32_t seed, int count) {
  Random random(seed);
  Soup soup;
  for (int i = 0; i < count; ++i) {
    glm::vec3 a = random.in_box(glm::vec3(-1), glm::vec3(1));
    glm::vec3 b = a + random.direction();
    glm::vec3 c = 0.5f * (a + b) + 1e-3f * random.direction();
    soup.add(a, b, c);
  }
  return soup;
}

// Dense clusters of tiny triangles plus a few huge ones that span everything: the SAH's
// uneven case.
Soup clustered_soup(uint32_t seed, int count) {
  Random random(seed);
  Soup soup;
  glm::vec3 centres[5];
  for (glm::vec3& c : centres) c = random.in_box(glm::vec3(-1), glm::vec3(1));
  for (int i = 0; i < count; ++i) {
    if (i % 100 == 0) {
      soup.add(random.in_box(glm::vec3(-1), glm::vec3(1)),
               random.in_box(glm::vec3(-1), glm::vec3(1)),
               random.in_box(glm::vec3(-1), glm::vec3(1)));
      continue;
    }
    glm::vec3 c = centres[random.below(5)] + 0.05f * random.direction();
    float size = random.uniform(0.001f, 0.02f);
    soup.add(c + size * random.direction(), c + size * random.direction(),
             c + size * random.direction());
  }
  return soup;
}

// Right triangles in axis-aligned planes with corners on a 1/8 grid: flat boxes, and many rays
// that start exactly on a box's face.
Soup axis_aligned_soup(uint32_t seed, int count) {
  Random random(seed);
  Soup soup;
  auto grid = [&]() { return float(int(random.below(17)) - 8) / 8.0f; };
  for (int i = 0; i < count; ++i) {
    glm::vec3 a(grid(), grid(), grid());
    int axis = int(random.below(3));
    glm::vec3 du(0.0f), dv(0.0f);
    du[(axis + 1) % 3] = float(1 + random.below(4)) / 8.0f;
    dv[(axis + 2) % 3] = float(1 + random.below(4)) / 8.0f;
    soup.add(a, a + du, a + dv);
  }
  return soup;
}

struct Ray {
  glm::vec3 origin, direction;
  float t_max;
};

// Rays of every kind through (and around) the soup's box: random directions, rays aimed at a
// triangle (so that many hit), unnormalised directions, and t_max short, long or ∞.
std::vector<Ray> random_rays(const Soup& soup, uint32_t seed, int count, bool at_edges = true) {
  Random random(seed);
  glm::vec3 lo, hi;
  soup.bounds(lo, hi);
  glm::vec3 margin = 0.25f * (hi - lo);
  float diagonal = glm::length(hi - lo);
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) {
    Ray ray;
    ray.origin = random.in_box(lo - margin, hi + margin);
    if (i % 2 == 0) {
      size_t t = random.below(uint32_t(soup.triangle_count()));
      glm::vec3 a = soup.corner(t, 0), b = soup.corner(t, 1), c = soup.corner(t, 2);
      // Mostly the centroid; every fourth ray a corner or an edge's midpoint, which lie on the
      // boxes' faces, where a slab test without its margins culls hits the triangle test makes.
      glm::vec3 target =
          at_edges && i % 8 == 0 ? (i % 16 == 0 ? a : 0.5f * (a + b)) : (a + b + c) / 3.0f;
      ray.direction = target - ray.origin;
    } else {
      ray.direction = random.direction() * random.uniform(0.1f, 10.0f);
    }
    switch (i % 3) {
      case 0:
        ray.t_max = kInf;
        break;
      case 1:
        ray.t_max = random.uniform(0.0f, 2.0f);
        break;
      default:
        ray.t_max = random.uniform(0.0f, 2.0f * diagonal / glm::length(ray.direction));
    }
    rays.push_back(ray);
  }
  return rays;
}

// The reference: every triangle of the input, in input order, through the same triangle test.
template <typename Accept>
bool brute_force_occluded(const Soup& soup, const Ray& ray, Accept&& accept) {
  for (size_t i = 0; i < soup.triangle_count(); ++i) {
    BvhTriangle tri = make_bvh_triangle(soup.corner(i, 0), soup.corner(i, 1), soup.corner(i, 2));
    float t, u, v;
    if (bvh_intersect_triangle(tri, ray.origin, ray.direction, ray.t_max, t, u, v) &&
        accept(uint32_t(i), u, v))
      return true;
  }
  return false;
}

// Rejects a deterministic third of the triangles outright and, on the others, the hits with
// u > 0.6, as an alpha test would: a traversal passing wrong ids or barycentrics disagrees.
bool alpha_like_accept(uint32_t id, float u, float) {
  return id % 3 != 0 && u <= 0.6f;
}

int max_depth(const BvhView& bvh) {
  if (bvh.node_count == 0) return 0;
  std::vector<std::pair<uint32_t, int>> stack = {{0u, 1}};
  int deepest = 0;
  while (!stack.empty()) {
    auto [node, level] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, level);
    if (bvh.nodes[node].count == 0) {
      stack.push_back({bvh.nodes[node].first_or_child, level + 1});
      stack.push_back({bvh.nodes[node].first_or_child + 1, level + 1});
    }
  }
  return deepest;
}

bool box_contains(const BvhNode& outer, glm::vec3 lo, glm::vec3 hi) {
  return glm::all(glm::lessThanEqual(outer.lo, lo)) && glm::all(glm::lessThanEqual(hi, outer.hi));
}

// What the traversal assumes of the builder's output: in-range adjacent children, leaves of
// 1..kBvhMaxLeafTriangles that together cover every triangle slot once, boxes that contain
// their children and their triangles' corners, ids that are a permutation of the input's
// non-degenerate triangles, and the depth bound.
void expect_well_formed(const Bvh& bvh, const Soup& soup) {
  BvhView view = bvh.view();
  ASSERT_EQ(bvh.triangles.size(), bvh.triangle_ids.size());
  if (bvh.triangles.empty()) {
    EXPECT_EQ(view.node_count, 0u);
    return;
  }
  EXPECT_LT(view.node_count, 2 * bvh.triangles.size());
  std::vector<int> covered(bvh.triangles.size(), 0);
  for (uint32_t i = 0; i < view.node_count; ++i) {
    const BvhNode& node = view.nodes[i];
    if (node.count == 0) {
      ASSERT_LT(node.first_or_child + 1, view.node_count) << "node " << i;
      ASSERT_GT(node.first_or_child, i) << "children come after their parent";
      for (uint32_t c = node.first_or_child; c < node.first_or_child + 2; ++c)
        EXPECT_TRUE(box_contains(node, view.nodes[c].lo, view.nodes[c].hi)) << i << "→" << c;
    } else {
      ASSERT_LE(node.count, kBvhMaxLeafTriangles) << "node " << i;
      ASSERT_LE(node.first_or_child + node.count, bvh.triangles.size()) << "node " << i;
      for (uint32_t s = node.first_or_child; s < node.first_or_child + node.count; ++s) {
        ++covered[s];
        uint32_t id = view.triangle_ids[s];
        glm::vec3 a = soup.corner(id, 0), b = soup.corner(id, 1), c = soup.corner(id, 2);
        EXPECT_TRUE(box_contains(node, glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))))
            << "triangle " << id << " outside leaf " << i;
        const BvhTriangle& t = view.triangles[s];
        EXPECT_TRUE(t.v0 == a && t.e1 == b - a && t.e2 == c - a) << "triangle " << id;
      }
    }
  }
  for (size_t s = 0; s < covered.size(); ++s) ASSERT_EQ(covered[s], 1) << "slot " << s;
  std::set<uint32_t> ids(bvh.triangle_ids.begin(), bvh.triangle_ids.end());
  EXPECT_EQ(ids.size(), bvh.triangle_ids.size()) << "an id appears twice";
  EXPECT_LE(max_depth(view), kBvhMaxDepth);
}

// bvh_occluded against the brute force on every ray, with an accept-all and the alpha-like
// callback; returns how many rays were occluded (accept-all), so callers can check the rays
// were a real mix of hits and misses.
int expect_matches_brute_force(const Bvh& bvh, const Soup& soup, const std::vector<Ray>& rays) {
  auto accept_all = [](uint32_t, float, float) { return true; };
  int occluded = 0, mismatches = 0;
  for (size_t r = 0; r < rays.size(); ++r) {
    const Ray& ray = rays[r];
    bool expected = brute_force_occluded(soup, ray, accept_all);
    bool got = bvh_occluded(bvh.view(), ray.origin, ray.direction, ray.t_max, accept_all);
    bool expected_alpha = brute_force_occluded(soup, ray, alpha_like_accept);
    bool got_alpha =
        bvh_occluded(bvh.view(), ray.origin, ray.direction, ray.t_max, alpha_like_accept);
    occluded += expected;
    if ((got != expected || got_alpha != expected_alpha) && ++mismatches <= 5)
      ADD_FAILURE() << "ray " << r << " origin (" << ray.origin.x << ", " << ray.origin.y << ", "
                    << ray.origin.z << ") direction (" << ray.direction.x << ", " << ray.direction.y
                    << ", " << ray.direction.z << ") t_max " << ray.t_max << ": bvh " << got << "/"
                    << got_alpha << ", brute force " << expected << "/" << expected_alpha;
  }
  EXPECT_EQ(mismatches, 0);
  return occluded;
}

TEST(Bvh, OccludedMatchesBruteForceOnRandomSoups) {
  struct Case {
    const char* name;
    Soup soup;
  };
  Case cases[] = {{"uniform", uniform_soup(1, 3000)},
                  {"slivers", sliver_soup(2, 2000)},
                  {"clustered", clustered_soup(3, 3000)},
                  {"axis-aligned", axis_aligned_soup(4, 2000)}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Bvh bvh = build(c.soup);
    ASSERT_EQ(bvh.triangles.size(), c.soup.triangle_count());
    expect_well_formed(bvh, c.soup);
    std::vector<Ray> rays = random_rays(c.soup, 100, 4000);
    int occluded = expect_matches_brute_force(bvh, c.soup, rays);
    // Both answers well represented, or the comparison proves little.
    EXPECT_GT(occluded, 400);
    EXPECT_LT(occluded, 3600);
  }
}

// The float answers against an independent reference: the same rays intersected with every
// triangle in double precision by Cramer's rule. Only rays that pass within 1e-4 (relative) of
// an edge, of t = 0 or of t_max may differ; they must be rare, and every other ray must agree.
TEST(Bvh, TriangleTestAgreesWithDoublePrecisionAwayFromEdges) {
  Soup soup = uniform_soup(5, 1000);
  Bvh bvh = build(soup);
  std::vector<Ray> rays = random_rays(soup, 200, 3000, false);
  constexpr double kMargin = 1e-4;
  int ambiguous = 0, occluded = 0;
  for (const Ray& ray : rays) {
    glm::dvec3 o(ray.origin), d(ray.direction);
    bool clear_hit = false, near_hit = false;
    for (size_t i = 0; i < soup.triangle_count(); ++i) {
      glm::dvec3 v0(soup.corner(i, 0)), v1(soup.corner(i, 1)), v2(soup.corner(i, 2));
      // Cramer's rule on o + t·d = v0 + u·(v1 − v0) + v·(v2 − v0).
      glm::dvec3 e1 = v1 - v0, e2 = v2 - v0, s = o - v0;
      double det = glm::dot(glm::cross(d, e2), e1);
      if (std::abs(det) < 1e-12 * glm::length(d) * glm::length(e1) * glm::length(e2)) continue;
      double u = glm::dot(glm::cross(d, e2), s) / det;
      double v = glm::dot(glm::cross(s, e1), d) / det;
      double t = glm::dot(glm::cross(s, e1), e2) / det;
      double w = 1 - u - v;
      double t_far = std::isinf(ray.t_max) ? 1e300 : double(ray.t_max);
      bool inside =
          u > kMargin && v > kMargin && w > kMargin && t > kMargin && t < t_far * (1 - kMargin);
      bool nearly =
          u > -kMargin && v > -kMargin && w > -kMargin && t > -kMargin && t < t_far * (1 + kMargin);
      clear_hit |= inside;
      near_hit |= nearly;
    }
    bool got = bvh_occluded(bvh.view(), ray.origin, ray.direction, ray.t_max,
                            [](uint32_t, float, float) { return true; });
    occluded += got;
    if (clear_hit) {
      EXPECT_TRUE(got);
    } else if (!near_hit) {
      EXPECT_FALSE(got);
    } else {
      ++ambiguous;
    }
  }
  EXPECT_LT(ambiguous, 30);
  EXPECT_GT(occluded, 300);
}

// A soup whose triangle 7 is the only one on the ray: z = 2, corners (0,0), (4,0), (0,4).
// From (1, 0.5, 0) along +z the hit is at t = 2 with u = 1/4 (towards v1) and v = 1/8
// (towards v2), all exact in float.
Soup one_known_triangle() {
  Soup soup;
  Random random(6);
  for (int i = 0; i < 20; ++i) {
    if (i == 7) {
      soup.add({0, 0, 2}, {4, 0, 2}, {0, 4, 2});
      continue;
    }
    glm::vec3 c = random.in_box(glm::vec3(-10, -10, 5), glm::vec3(10, 10, 10));
    soup.add(c, c + glm::vec3(1, 0, 0), c + glm::vec3(0, 1, 0));
  }
  return soup;
}

TEST(Bvh, AcceptSeesTheOriginalIdAndTheHitsBarycentrics) {
  Soup soup = one_known_triangle();
  Bvh bvh = build(soup);
  std::vector<std::tuple<uint32_t, float, float>> offered;
  bool occluded =
      bvh_occluded(bvh.view(), {1, 0.5f, 0}, {0, 0, 1}, kInf, [&](uint32_t id, float u, float v) {
        offered.emplace_back(id, u, v);
        return true;
      });
  EXPECT_TRUE(occluded);
  ASSERT_EQ(offered.size(), 1u);
  EXPECT_EQ(std::get<0>(offered[0]), 7u);
  EXPECT_EQ(std::get<1>(offered[0]), 0.25f);
  EXPECT_EQ(std::get<2>(offered[0]), 0.125f);

  // The triangle test reports the same hit, t included.
  float t, u, v;
  ASSERT_TRUE(bvh_intersect_triangle(make_bvh_triangle({0, 0, 2}, {4, 0, 2}, {0, 4, 2}),
                                     {1, 0.5f, 0}, {0, 0, 1}, kInf, t, u, v));
  EXPECT_EQ(t, 2.0f);
  EXPECT_EQ(u, 0.25f);
  EXPECT_EQ(v, 0.125f);
  // And either face: the same ray coming down from above.
  ASSERT_TRUE(bvh_intersect_triangle(make_bvh_triangle({0, 0, 2}, {4, 0, 2}, {0, 4, 2}),
                                     {1, 0.5f, 4}, {0, 0, -1}, kInf, t, u, v));
  EXPECT_EQ(t, 2.0f);
  EXPECT_EQ(u, 0.25f);
  EXPECT_EQ(v, 0.125f);
}

// Two square occluders across the ray, each two triangles: the near one (ids 0, 1) at z = 1,
// the far one (ids 2, 3) at z = 2, plus unrelated triangles off to the side.
Soup two_occluders() {
  Soup soup;
  for (float z : {1.0f, 2.0f}) {
    soup.add({-1, -1, z}, {1, -1, z}, {1, 1, z});
    soup.add({-1, -1, z}, {1, 1, z}, {-1, 1, z});
  }
  Random random(7);
  for (int i = 0; i < 50; ++i) {
    glm::vec3 c = random.in_box(glm::vec3(3, -5, -5), glm::vec3(8, 5, 5));
    soup.add(c, c + random.direction(), c + random.direction());
  }
  return soup;
}

TEST(Bvh, RejectedOccluderLetsTheRayThroughToTheOneBehind) {
  Soup soup = two_occluders();
  Bvh bvh = build(soup);
  // (0.3, 0.2) is below the diagonal x = y: triangles 0 (near) and 2 (far).
  const glm::vec3 origin(0.3f, 0.2f, 0.0f), up(0, 0, 1);
  std::set<uint32_t> offered;
  uint32_t accepted = ~0u;
  auto reject_near = [&](uint32_t id, float, float) {
    offered.insert(id);
    if (id <= 1) return false;
    accepted = id;
    return true;
  };
  EXPECT_TRUE(bvh_occluded(bvh.view(), origin, up, kInf, reject_near));
  EXPECT_EQ(accepted, 2u);
  EXPECT_TRUE(offered.count(2));
  EXPECT_FALSE(offered.count(1) || offered.count(3)) << "the ray misses triangles 1 and 3";

  offered.clear();
  auto reject_all = [&](uint32_t id, float, float) {
    offered.insert(id);
    return false;
  };
  EXPECT_FALSE(bvh_occluded(bvh.view(), origin, up, kInf, reject_all));
  EXPECT_EQ(offered, (std::set<uint32_t>{0, 2}));

  // With the light between the two, the far one does not count even when the near one is cut.
  EXPECT_FALSE(bvh_occluded(bvh.view(), origin, up, 1.5f, reject_near));
  EXPECT_TRUE(
      bvh_occluded(bvh.view(), origin, up, 1.5f, [](uint32_t, float, float) { return true; }));
}

TEST(Bvh, OnlyOccludersStrictlyBetweenTheOriginAndTMaxCount) {
  Soup soup = two_occluders();
  Bvh bvh = build(soup);
  auto occluded = [&](glm::vec3 origin, glm::vec3 direction, float t_max) {
    return bvh_occluded(bvh.view(), origin, direction, t_max,
                        [](uint32_t, float, float) { return true; });
  };
  const glm::vec3 origin(0.3f, 0.2f, 0.0f), up(0, 0, 1);
  // The near occluder is at t = 1 exactly.
  EXPECT_FALSE(occluded(origin, up, 1.0f)) << "an occluder at t_max is at the light";
  EXPECT_TRUE(occluded(origin, up, std::nextafter(1.0f, 2.0f)));
  EXPECT_FALSE(occluded(origin, up, 0.999f));
  EXPECT_TRUE(occluded(origin, up, 1.001f));
  EXPECT_TRUE(occluded(origin, up, kInf));
  // t is in units of the direction's length: along 4·up the occluder is at t = 1/4.
  EXPECT_FALSE(occluded(origin, 4.0f * up, 0.25f));
  EXPECT_TRUE(occluded(origin, 4.0f * up, 0.2501f));
  // Behind the origin, or at it (t = 0: a ray leaving the occluder's own surface), nothing
  // counts.
  EXPECT_FALSE(occluded({0.3f, 0.2f, 3.0f}, up, kInf));
  EXPECT_FALSE(occluded({0.3f, 0.2f, 2.0f}, up, kInf));
  EXPECT_TRUE(occluded({0.3f, 0.2f, 1.0f}, up, kInf)) << "the far occluder, at t = 1";
  // An empty interval: nothing, whatever lies on the ray.
  EXPECT_FALSE(occluded(origin, up, 0.0f));
  EXPECT_FALSE(occluded(origin, up, -1.0f));
}

TEST(Bvh, AxisParallelRaysMatchBruteForce) {
  Soup soup = axis_aligned_soup(8, 1500);
  Bvh bvh = build(soup);
  expect_well_formed(bvh, soup);
  Random random(9);
  std::vector<Ray> rays;
  const glm::vec3 axes[] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},  {0, -1, 0}, {0, 0, 1},
                            {0, 0, -1}, {1, 1, 0},  {0, -1, 1}, {1, 0, -1}};
  for (int i = 0; i < 6000; ++i) {
    Ray ray;
    ray.direction = axes[i % 9];
    ray.t_max = i % 2 ? kInf : random.uniform(0.0f, 3.0f);
    if (i % 3 == 0) {
      // On the grid the triangles' corners and edges lie on.
      auto grid = [&]() { return float(int(random.below(21)) - 10) / 8.0f; };
      ray.origin = {grid(), grid(), grid()};
    } else if (i % 3 == 1) {
      // On some node's box faces, so that (bound − origin) · ∞ is 0 · ∞ = NaN on that axis.
      const BvhNode& node = bvh.nodes[random.below(uint32_t(bvh.nodes.size()))];
      ray.origin = random.in_box(glm::vec3(-1.5f), glm::vec3(1.5f));
      for (int a = 0; a < 3; ++a)
        if (random.below(2)) ray.origin[a] = random.below(2) ? node.lo[a] : node.hi[a];
    } else {
      ray.origin = random.in_box(glm::vec3(-1.5f), glm::vec3(1.5f));
    }
    rays.push_back(ray);
  }
  int occluded = expect_matches_brute_force(bvh, soup, rays);
  EXPECT_GT(occluded, 600);
  EXPECT_LT(occluded, 5400);

  // By hand: straight down onto a flat triangle (zero x and y direction) hits it, an inch
  // beside it misses, and a ray in its plane (zero z direction) grazes nothing.
  Soup flat;
  flat.add({0, 0, 1}, {1, 0, 1}, {0, 1, 1});
  Bvh one = build(flat);
  auto accept_all = [](uint32_t, float, float) { return true; };
  EXPECT_TRUE(bvh_occluded(one.view(), {0.25f, 0.25f, 5}, {0, 0, -1}, kInf, accept_all));
  EXPECT_TRUE(bvh_occluded(one.view(), {0.0f, 0.25f, 5}, {0, 0, -1}, kInf, accept_all))
      << "on the edge u = 0: edges count";
  EXPECT_FALSE(bvh_occluded(one.view(), {-0.01f, 0.25f, 5}, {0, 0, -1}, kInf, accept_all));
  EXPECT_FALSE(bvh_occluded(one.view(), {-1, 0.25f, 1}, {1, 0, 0}, kInf, accept_all));
}

TEST(Bvh, NonFiniteOrZeroRaysAreNeverOccluded) {
  Soup soup = uniform_soup(10, 500);
  Bvh bvh = build(soup);
  int calls = 0;
  auto count_calls = [&](uint32_t, float, float) {
    ++calls;
    return true;
  };
  // Aimed at triangle 0's centroid, so that it is occluded until broken.
  const glm::vec3 origin(0.0f, 0.0f, -3.0f);
  const glm::vec3 direction =
      (soup.corner(0, 0) + soup.corner(0, 1) + soup.corner(0, 2)) / 3.0f - origin;
  ASSERT_TRUE(bvh_occluded(bvh.view(), origin, direction, kInf, count_calls))
      << "the finite ray this test breaks is occluded";
  calls = 0;
  for (float bad : {kNaN, kInf, -kInf}) {
    for (int a = 0; a < 3; ++a) {
      glm::vec3 o = origin, d = direction;
      o[a] = bad;
      EXPECT_FALSE(bvh_occluded(bvh.view(), o, direction, kInf, count_calls)) << bad << " " << a;
      d[a] = bad;
      EXPECT_FALSE(bvh_occluded(bvh.view(), origin, d, kInf, count_calls)) << bad << " " << a;
    }
  }
  EXPECT_FALSE(bvh_occluded(bvh.view(), origin, glm::vec3(0.0f), kInf, count_calls));
  EXPECT_FALSE(bvh_occluded(bvh.view(), origin, direction, kNaN, count_calls));
  EXPECT_EQ(calls, 0);

  // An empty BVH, and one whose every triangle was left out, occlude nothing.
  Bvh empty;
  empty.build(nullptr, nullptr, 0);
  EXPECT_EQ(empty.view().node_count, 0u);
  EXPECT_FALSE(bvh_occluded(empty.view(), origin, direction, kInf, count_calls));
  EXPECT_FALSE(bvh_occluded(BvhView{}, origin, direction, kInf, count_calls));
}

TEST(Bvh, DegenerateAndNonFiniteTrianglesAreLeftOut) {
  Soup soup = uniform_soup(11, 200);
  std::set<uint32_t> kept;
  for (uint32_t i = 0; i < 200; ++i) kept.insert(i);
  auto add_bad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c) { soup.add(a, b, c); };
  add_bad({0, 0, 0}, {0, 0, 0}, {1, 0, 0});                             // two corners equal
  add_bad({0, 0, 0}, {1, 1, 1}, {2, 2, 2});                             // collinear
  add_bad({0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f});  // a point
  add_bad({kNaN, 0, 0}, {1, 0, 0}, {0, 1, 0});
  add_bad({0, 0, 0}, {kInf, 0, 0}, {0, 1, 0});
  add_bad({0, 0, 0}, {1, 0, 0}, {0, -kInf, 0});
  add_bad({-3e38f, 0, 0}, {3e38f, 0, 0}, {0, 1, 0});  // finite corners, an edge that overflows
  soup.add({-1, -1, 3}, {1, -1, 3}, {0, 1, 3});       // a good one after the bad ones
  kept.insert(uint32_t(soup.triangle_count() - 1));

  Bvh bvh = build(soup);
  EXPECT_EQ(std::set<uint32_t>(bvh.triangle_ids.begin(), bvh.triangle_ids.end()), kept);
  expect_well_formed(bvh, soup);
  // The ray through the last triangle (at t = 7) finds it, stopping short of the soup (t ≥ 8.8).
  uint32_t hit = ~0u;
  EXPECT_TRUE(
      bvh_occluded(bvh.view(), {0, 0, 10}, {0, 0, -1}, 7.5f, [&](uint32_t id, float, float) {
        hit = id;
        return true;
      }));
  EXPECT_EQ(hit, uint32_t(soup.triangle_count() - 1));

  Soup only_bad;
  only_bad.add({0, 0, 0}, {0, 0, 0}, {1, 0, 0});
  only_bad.add({kNaN, 0, 0}, {1, 0, 0}, {0, 1, 0});
  Bvh none = build(only_bad);
  EXPECT_EQ(none.view().node_count, 0u);
  EXPECT_FALSE(bvh_occluded(none.view(), {0.2f, 0.2f, 1}, {0, 0, -1}, kInf,
                            [](uint32_t, float, float) { return true; }));
}

TEST(Bvh, BuildIsDeterministic) {
  Soup soup = clustered_soup(12, 5000);
  Bvh a = build(soup), b = build(soup);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(0, std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(BvhNode)));
  EXPECT_EQ(a.triangle_ids, b.triangle_ids);
  // Rebuilding an existing Bvh replaces its arrays.
  a.build(soup.positions.data(), soup.indices.data(), 10);
  EXPECT_EQ(a.triangles.size(), 10u);
}

// Every triangle in one place: the SAH finds no split at all (every centroid in one bin), and
// the median fallback must still split down to small leaves, in ⌈log₂(n / 4)⌉ + 1 levels.
TEST(Bvh, IdenticalTrianglesFallBackToMedianSplits) {
  Soup stacked;
  for (int i = 0; i < 3000; ++i) stacked.add({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  Bvh bvh = build(stacked);
  expect_well_formed(bvh, stacked);
  // Halving 3000 ten times leaves 2 or 3 triangles per leaf, on the 11th level.
  EXPECT_EQ(max_depth(bvh.view()), 11);
  expect_matches_brute_force(bvh, stacked, random_rays(stacked, 13, 1000));
}

// The depth guarantee is a guard, not a property of the SAH: on float inputs the SAH alone
// rarely comes near 60 levels, so a smaller limit shows the guard at work. Wherever the SAH's
// split would leave too few levels it must fall back to halving, and the tree must stay exact.
TEST(Bvh, DepthLimitHoldsWhereTheSahWouldGoDeeper) {
  Soup soup = clustered_soup(15, 400);  // halving needs 8 levels: 400 → 200 → … → 4
  int unlimited = max_depth(build(soup).view());
  ASSERT_GT(unlimited, 10) << "the SAH tree must be deeper than the limits below test";
  std::vector<Ray> rays = random_rays(soup, 16, 1000);
  for (int limit : {8, 9, 10}) {
    SCOPED_TRACE(limit);
    Bvh bvh;
    bvh.build(soup.positions.data(), soup.indices.data(), soup.triangle_count(), limit);
    EXPECT_LE(max_depth(bvh.view()), limit);
    expect_well_formed(bvh, soup);
    expect_matches_brute_force(bvh, soup, rays);
  }
  Bvh bvh;
  EXPECT_THROW(bvh.build(soup.positions.data(), soup.indices.data(), soup.triangle_count(), 7),
               std::invalid_argument);
  EXPECT_THROW(bvh.build(soup.positions.data(), soup.indices.data(), soup.triangle_count(),
                         kBvhMaxDepth + 1),
               std::invalid_argument);
}

// A real model from ../shared/assets, all its objects moved to world space as one soup.
Soup load_mesh(const std::string& relative) {
  std::unique_ptr<SceneData> scene = load_bare_model(test::shared_path(relative), LoadOptions{});
  Soup soup;
  for (const Object& object : scene->objects) {
    const MeshGeometry& mesh = *object.geometry;
    uint32_t base = uint32_t(soup.positions.size());
    for (glm::vec3 p : mesh.positions)
      soup.positions.push_back(glm::vec3(object.model * glm::vec4(p, 1.0f)));
    for (uint32_t i : mesh.indices) soup.indices.push_back(base + i);
  }
  return soup;
}

void check_mesh(const std::string& relative) {
  Soup soup = load_mesh(relative);
  ASSERT_GT(soup.triangle_count(), 1000u);
  Bvh bvh = build(soup);
  EXPECT_GT(bvh.triangles.size(), soup.triangle_count() * 99 / 100);
  expect_well_formed(bvh, soup);
  std::vector<Ray> rays = random_rays(soup, 14, 2000);
  int occluded = expect_matches_brute_force(bvh, soup, rays);
  EXPECT_GT(occluded, 200);
  EXPECT_LT(occluded, 1800);
}

TEST(Bvh, DragonMatchesBruteForce) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  check_mesh("assets/stanford_dragon_100k/dragon.obj");
}

TEST(Bvh, DiabloMatchesBruteForce) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  check_mesh("assets/tinyrenderer_diablo3_pose/diablo3_pose.obj");
}

}  // namespace
}  // namespace facet
