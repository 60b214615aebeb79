// MSAA coverage against the analytic area (SPEC §4 sample positions): for horizontal and vertical
// edges the resolved coverage of a pixel is within 1/(2N) of the covered area; over 10,000 random
// edges the mean absolute error stays under the bounds the standard D3D patterns achieve.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pipeline/screen_scene.h"

namespace facet {
namespace {

using test::Coverage;
using test::TestScene;

// Area of the unit pixel [px, px+1]×[py, py+1] on the side of the line through `a` with direction
// `d` where cross(d, p - a) > 0 (Sutherland–Hodgman on the square, then the shoelace formula).
double covered_area(double px, double py, glm::dvec2 a, glm::dvec2 d) {
  std::vector<glm::dvec2> poly = {{px, py}, {px + 1, py}, {px + 1, py + 1}, {px, py + 1}}, out;
  auto side = [&](glm::dvec2 p) { return d.x * (p.y - a.y) - d.y * (p.x - a.x); };
  for (size_t i = 0; i < poly.size(); ++i) {
    glm::dvec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    double sp = side(p), sq = side(q);
    if (sp >= 0) out.push_back(p);
    if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
  }
  double area = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    glm::dvec2 p = out[i], q = out[(i + 1) % out.size()];
    area += p.x * q.y - q.x * p.y;
  }
  return std::abs(area) / 2;
}

// Coverage of pixel (8, 8) by a huge triangle one of whose edges is the line (a, d), the inside
// being the side where cross(d, p - a) > 0.
double pixel_coverage(int samples, glm::dvec2 a, glm::dvec2 d) {
  TestScene scene(16, 16, samples);
  glm::dvec2 n(-d.y, d.x);  // points to the inside (y down: cross(d, n) > 0)
  glm::dvec2 p0 = a - d * 200.0, p1 = a + d * 200.0, p2 = a + n * 200.0;
  scene.triangle(p0, p1, p2);
  Coverage coverage = scene.rasterize();
  int hits = 0;
  for (int s = 0; s < samples; ++s) hits += coverage.at(8, 8, s);
  return double(hits) / samples;
}

TEST(Msaa, AxisAlignedEdgesWithinHalfASampleStep) {
  for (int samples : {2, 4, 8}) {
    for (int step = 0; step <= 32; ++step) {
      double f = step / 32.0 + 1.0 / 512;  // never exactly on a sample row
      // Horizontal edge at y = 8 + f, inside below it; vertical edge at x = 8 + f, inside to
      // its right: either way the covered area is 1 - f.
      double expected = std::max(0.0, 1.0 - f);
      double horizontal = pixel_coverage(samples, {8 + f, 8 + f}, {1, 0});
      double vertical = pixel_coverage(samples, {8 + f, 8 + f}, {0, -1});
      EXPECT_LE(std::abs(horizontal - expected), 1.0 / (2 * samples))
          << samples << "x, horizontal edge at +" << f;
      EXPECT_LE(std::abs(vertical - expected), 1.0 / (2 * samples))
          << samples << "x, vertical edge at +" << f;
    }
  }
}

TEST(Msaa, RandomEdgesMeanErrorWithinBounds) {
  struct Bound {
    int samples;
    double max_mean_error;
  };
  for (Bound bound : {Bound{1, 0.2}, Bound{2, 0.125}, Bound{4, 0.075}, Bound{8, 0.047}}) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> angle(0, 2 * test::kPiForTests), offset(-1, 1);
    double total = 0;
    const int kEdges = 10000;
    for (int i = 0; i < kEdges; ++i) {
      double theta = angle(rng);
      glm::dvec2 d(std::cos(theta), std::sin(theta));
      // Uniform over the lines that cross the pixel: for direction d, the signed distance from
      // the pixel centre is uniform in ±(|d.x| + |d.y|)/2. (The reference figures,
      // ≈ 0.19 / 0.120 / 0.070 / 0.044, are for this distribution.)
      double reach = (std::abs(d.x) + std::abs(d.y)) / 2;
      glm::dvec2 a = glm::dvec2(8.5, 8.5) + glm::dvec2(-d.y, d.x) * (offset(rng) * reach);
      total += std::abs(pixel_coverage(bound.samples, a, d) - covered_area(8, 8, a, d));
    }
    double mean = total / kEdges;
    RecordProperty("mean_error_" + std::to_string(bound.samples) + "x", std::to_string(mean));
    std::printf("MSAA %dx: mean absolute coverage error over %d random edges = %.4f\n",
                bound.samples, kEdges, mean);
    EXPECT_LE(mean, bound.max_mean_error) << bound.samples << "x";
  }
}

}  // namespace
}  // namespace facet
