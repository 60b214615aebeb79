// Triangulation of polygonal faces (io/polygon_triangulation.h): convex ones are the fan from
// their first corner, concave ones are cut into triangles that cover exactly the polygon, in any
// plane and either winding; and the OBJ loader uses it for every face, forward references
// included, and refuses text in a wide encoding by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "io/obj_loader.h"
#include "io/polygon_triangulation.h"
#include "support/test_support.h"

namespace facet {
namespace {

using Points = std::vector<glm::vec3>;

// Twice the signed area of the polygon's projection along z (shoelace), in double.
double shoelace(const Points& p) {
  double twice = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const glm::vec3 &a = p[i], &b = p[(i + 1) % p.size()];
    twice += double(a.x) * b.y - double(b.x) * a.y;
  }
  return twice;
}

// The triangles' areas in the plane z = 0: their sum, the smallest and the largest (signed,
// counter-clockwise positive).
struct Cover {
  double area = 0, smallest = INFINITY, largest = -INFINITY;
};
Cover cover(const Points& p, const std::vector<uint32_t>& triangles) {
  Cover c;
  for (size_t t = 0; t < triangles.size(); t += 3) {
    const glm::vec3 &a = p[triangles[t]], &b = p[triangles[t + 1]], &d = p[triangles[t + 2]];
    const double twice =
        (double(b.x) - a.x) * (double(d.y) - a.y) - (double(b.y) - a.y) * (double(d.x) - a.x);
    c.area += twice / 2;
    c.smallest = std::min(c.smallest, twice / 2);
    c.largest = std::max(c.largest, twice / 2);
  }
  return c;
}

// A C-shaped ring: an annulus of radii 1 and 0.9 with a gap of `gap_degrees`, `n` corners a
// side, counter-clockwise (the 64-corner concave ring).
Points ring(int n, double gap_degrees) {
  Points p;
  const double half_gap = gap_degrees / 2, span = 360 - gap_degrees;
  for (int i = 0; i < n; ++i) {
    const double a = (half_gap + span * i / (n - 1)) * std::numbers::pi / 180;
    p.push_back({float(std::cos(a)), float(std::sin(a)), 0});
  }
  for (int i = 0; i < n; ++i) {
    const double a = (360 - half_gap - span * i / (n - 1)) * std::numbers::pi / 180;
    p.push_back({float(0.9 * std::cos(a)), float(0.9 * std::sin(a)), 0});
  }
  return p;
}

// A star of `points` tips, radii 1 and 0.4.
Points star(int points) {
  Points p;
  for (int i = 0; i < 2 * points; ++i) {
    const double a = i * std::numbers::pi / points, r = i % 2 ? 0.4 : 1.0;
    p.push_back({float(r * std::cos(a)), float(r * std::sin(a)), 0});
  }
  return p;
}

const Points kL = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}};
// A comb: three teeth up from a bar.
const Points kComb = {{0, 0, 0}, {5, 0, 0}, {5, 3, 0}, {4, 3, 0}, {4, 1, 0}, {3, 1, 0},
                      {3, 3, 0}, {2, 3, 0}, {2, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}};

TEST(PolygonTriangulation, ConcavePolygonsAreCoveredExactlyOnce) {
  for (const auto& [name, polygon] : std::vector<std::pair<std::string, Points>>{
           {"ring", ring(32, 10)}, {"star", star(7)}, {"L", kL}, {"comb", kComb}}) {
    SCOPED_TRACE(name);
    std::vector<uint32_t> triangles;
    EXPECT_EQ(triangulate_polygon(polygon.data(), polygon.size(), triangles),
              Triangulation::kEarClipped);
    ASSERT_EQ(triangles.size(), (polygon.size() - 2) * 3);
    const Cover c = cover(polygon, triangles);
    // Every triangle turns the polygon's way and none overlaps (their areas add up to the
    // polygon's, which a fan of a concave polygon's overlapping triangles would exceed).
    EXPECT_GE(c.smallest, 0.0);
    EXPECT_NEAR(c.area, shoelace(polygon) / 2, 1e-9 * std::abs(shoelace(polygon)));
  }
}

TEST(PolygonTriangulation, ClockwiseAndTiltedPolygonsKeepTheirWinding) {
  // The comb wound the other way, then turned out of the XY plane: the triangles must wind
  // as the polygon does, which is what makes a face front- or back-facing.
  Points reversed(kComb.rbegin(), kComb.rend());
  std::vector<uint32_t> triangles;
  triangulate_polygon(reversed.data(), reversed.size(), triangles);
  const Cover c = cover(reversed, triangles);
  EXPECT_LE(c.largest, 0.0);  // clockwise: every triangle clockwise too
  EXPECT_NEAR(c.area, shoelace(reversed) / 2, 1e-9);
  // Tilted: x, y, z → (x, y·0.6, y·0.8); the plane's normal is no longer an axis.
  Points tilted;
  for (const glm::vec3& p : kComb) tilted.push_back({p.x, p.y * 0.6f, p.y * 0.8f});
  triangles.clear();
  EXPECT_EQ(triangulate_polygon(tilted.data(), tilted.size(), triangles),
            Triangulation::kEarClipped);
  double area = 0;
  for (size_t t = 0; t < triangles.size(); t += 3) {
    const glm::vec3 n = glm::cross(tilted[triangles[t + 1]] - tilted[triangles[t]],
                                   tilted[triangles[t + 2]] - tilted[triangles[t]]);
    EXPECT_GE(n.z, -1e-6f) << "triangle " << t / 3 << " turned over";
    area += 0.5 * glm::length(n);
  }
  EXPECT_NEAR(area, shoelace(kComb) / 2, 1e-5);
}

TEST(PolygonTriangulation, ConvexAndDegeneratePolygonsAreTheFan) {
  const Points hexagon = {{2, 0, 0},  {1, 1.7f, 0},   {-1, 1.7f, 0},
                          {-2, 0, 0}, {-1, -1.7f, 0}, {1, -1.7f, 0}};
  // A square with a corner in the middle of one side (a turn of 0 is not concave).
  const Points square = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  const Points line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};  // no area: no plane
  for (const Points* polygon : {&hexagon, &square, &line}) {
    std::vector<uint32_t> triangles;
    EXPECT_EQ(triangulate_polygon(polygon->data(), polygon->size(), triangles),
              Triangulation::kFan);
    std::vector<uint32_t> fan;
    for (uint32_t i = 1; i + 1 < polygon->size(); ++i) fan.insert(fan.end(), {0, i, i + 1});
    EXPECT_EQ(triangles, fan);
  }
}

TEST(PolygonTriangulation, HugeConcavePolygonsAreFannedAndSaySo) {
  const Points big = ring(int(kMaxEarClippedCorners / 2) + 1, 10);
  std::vector<uint32_t> triangles;
  EXPECT_EQ(triangulate_polygon(big.data(), big.size(), triangles), Triangulation::kFanTooLarge);
  EXPECT_EQ(triangles.size(), (big.size() - 2) * 3);
}

std::string write(const std::string& name, const std::string& bytes) {
  const std::string path = test::scratch_dir("polygon_triangulation_" + name) + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(ObjLoader, ConcaveFacesAreEarClippedEvenWithForwardReferences) {
  // The L, its face given before its vertices (OBJ allows forward references).
  std::string text = "f 1 2 3 4 5 6\n";
  for (const glm::vec3& p : kL)
    text += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " 0\n";
  Diagnostics diagnostics;
  const MeshFile model = load_obj(write("l.obj", text), Limits{}, diagnostics);
  ASSERT_EQ(model.corners.size(), 12u);
  std::vector<uint32_t> triangles;
  for (const MeshCorner& c : model.corners) triangles.push_back(uint32_t(c.position));
  const Cover c = cover(model.positions, triangles);
  EXPECT_GE(c.smallest, 0.0);
  EXPECT_NEAR(c.area, 4.0, 1e-6);  // the L's area; the fan from corner 0 would cover 4.5
  EXPECT_TRUE(diagnostics.warnings().empty());
}

TEST(ObjLoader, WideTextIsOneClearError) {
  const std::string ascii = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  auto widen = [&](int width, bool big_endian, bool bom) {
    std::string out;
    auto put = [&](uint32_t code) {
      for (int b = 0; b < width; ++b) {
        const int shift = 8 * (big_endian ? width - 1 - b : b);
        out += char((code >> shift) & 0xFF);
      }
    };
    if (bom) put(0xFEFF);
    for (char c : ascii) put(uint8_t(c));
    return out;
  };
  struct Case {
    int width;
    bool big_endian, bom;
    const char* encoding;
  };
  for (const Case& c :
       {Case{2, false, true, "UTF-16 (little-endian)"}, Case{2, true, true, "UTF-16 (big-endian)"},
        Case{2, false, false, "UTF-16 (little-endian)"},
        Case{2, true, false, "UTF-16 (big-endian)"}, Case{4, false, true, "UTF-32 (little-endian)"},
        Case{4, true, false, "UTF-32 (big-endian)"}}) {
    SCOPED_TRACE(c.encoding);
    const std::string path = write("wide.obj", widen(c.width, c.big_endian, c.bom));
    Diagnostics diagnostics;
    try {
      load_obj(path, Limits{}, diagnostics);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": this OBJ is " + c.encoding +
                                           " text; facet reads ASCII or UTF-8 (convert it, e.g. "
                                           "with iconv -f " +
                                           std::string(c.encoding).substr(0, 6) + " -t UTF-8)");
    }
    EXPECT_TRUE(diagnostics.warnings().empty());
  }
  // UTF-8 with a byte-order mark and non-ASCII names is read.
  Diagnostics diagnostics;
  const MeshFile model = load_obj(write("utf8.obj",
                                        "\xEF\xBB\xBFo Stra\xC3\x9F"
                                        "e\n" +
                                            ascii),
                                  Limits{}, diagnostics);
  EXPECT_EQ(model.corners.size(), 3u);
}

}  // namespace
}  // namespace facet
