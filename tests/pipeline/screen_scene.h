// Triangles given directly in screen pixels, run through the real setup stage and the real
// coverage walk, with hits counted per sample: the harness of the exact coverage tests.
#pragma once

#include <glm/vec2.hpp>
#include <vector>

#include "pipeline/raster.h"
#include "pipeline/stages.h"

namespace facet::test {

constexpr int kScreenSize = 64;
constexpr double kPiForTests = 3.14159265358979323846;

struct Coverage {
  int width, height, samples;
  std::vector<int> hits;  // per sample
  int at(int x, int y, int s = 0) const { return hits[(size_t(y) * width + x) * samples + s]; }
};

struct TestScene {
  FrameView view;
  VertexBuffer vertices;
  std::vector<SourceTriangle> triangles;

  explicit TestScene(int width = kScreenSize, int height = kScreenSize, int samples = 1,
                     CullMode cull = CullMode::kNone) {
    view.width = width;
    view.height = height;
    view.samples = samples;
    view.cull = cull;
  }
  // A vertex at pixel position (x, y) (y down), NDC depth z, with clip w (any positive w gives
  // the same screen position).
  uint32_t vertex(double x, double y, double z = 0.0, double w = 1.0) {
    double x_ndc = 2.0 * x / view.width - 1.0, y_ndc = 1.0 - 2.0 * y / view.height;
    vertices.clip.push_back(glm::vec4(float(x_ndc * w), float(y_ndc * w), float(z * w), float(w)));
    return uint32_t(vertices.clip.size() - 1);
  }
  void clip_vertex(glm::vec4 clip) { vertices.clip.push_back(clip); }
  void triangle(uint32_t a, uint32_t b, uint32_t c) {
    triangles.push_back({{a, b, c}, 0, false, false});
  }
  // Three new vertices, in order (argument evaluation order is unspecified, so not inline).
  void triangle(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, double z = 0.0, double w = 1.0) {
    uint32_t ia = vertex(a.x, a.y, z, w);
    uint32_t ib = vertex(b.x, b.y, z, w);
    uint32_t ic = vertex(c.x, c.y, z, w);
    triangle(ia, ib, ic);
  }

  std::vector<TriangleSetup> setup(std::vector<TriangleAttributes>* attributes = nullptr) const {
    std::vector<TriangleSetup> setups;
    std::vector<TriangleAttributes> unused;
    SetupChunks chunks;
    run_setup(vertices, triangles, view, 1, chunks, setups, attributes ? *attributes : unused);
    return setups;
  }

  Coverage rasterize() const {
    std::vector<TriangleSetup> setups = setup();
    Coverage coverage{view.width, view.height, view.samples, {}};
    coverage.hits.assign(size_t(view.width) * view.height * view.samples, 0);
    for (const TriangleSetup& t : setups) {
      rasterize_triangle(t, 0, 0, view.width - 1, view.height - 1, sample_pattern(view.samples),
                         [&](int x, int y, int s, float) {
                           ++coverage.hits[(size_t(y) * view.width + x) * view.samples + s];
                         });
    }
    return coverage;
  }
};

}  // namespace facet::test
