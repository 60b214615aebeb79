// Tests of facet's PLY and STL loaders: one small mesh written here in every form (ASCII PLY,
// binary PLY of both byte orders, ASCII and binary STL, OBJ) must load as the same triangles to
// the bit; the attributes PLY carries (colours, UVs under their several names, normals, doubles);
// STL's form detection and ASCII quirks; hostile files, each a one-line InputError naming the
// file (a header claiming 2^40 vertices refused without allocating for them); and every PLY and
// STL under ../shared/assets with the triangle counts its SOURCE.md states.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <glm/glm.hpp>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "io/obj_loader.h"
#include "io/ply_loader.h"
#include "io/stl_loader.h"
#include "support/allocation_counter.h"
#include "support/test_support.h"

namespace facet {
namespace {

namespace fs = std::filesystem;

using Bytes = std::string;

std::string write_file(const std::string& dir, const std::string& name, const Bytes& content) {
  const fs::path path = fs::path(dir) / name;
  fs::create_directories(path.parent_path());
  std::FILE* file = std::fopen(path.string().c_str(), "wb");
  EXPECT_NE(file, nullptr) << path;
  std::fwrite(content.data(), 1, content.size(), file);
  std::fclose(file);
  return path.string();
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// Writers for the test's own files

void put_bytes(Bytes& out, const void* p, size_t n, bool big_endian) {
  const auto* b = static_cast<const unsigned char*>(p);
  // The test machine is little-endian (x86-64, as facet's CI); a big-endian value is the
  // reversed bytes.
  for (size_t i = 0; i < n; ++i) out += char(b[big_endian ? n - 1 - i : i]);
}
template <class T>
void put(Bytes& out, T value, bool big_endian = false) {
  put_bytes(out, &value, sizeof value, big_endian);
}

// Round-trip text for a float: 9 significant digits are exact (max_digits10).
std::string text(float v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", double(v));
  return buffer;
}

struct TestMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<int, 3>> faces;  // counter-clockwise
};

// An irregular octahedron (no two edges alike, coordinates that are not exact in decimal), with
// its faces wound counter-clockwise seen from outside.
TestMesh octahedron() {
  TestMesh m;
  m.positions = {{1.1f, 0.05f, -0.2f},  {-0.9f, 0.1f, 0.3f},  {0.07f, 1.3f, 0.1f},
                 {0.1f, -1.7f, -0.05f}, {0.2f, -0.1f, 1.05f}, {-0.15f, 0.2f, -0.85f}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

Bytes ascii_ply(const TestMesh& m) {
  Bytes out = "ply\nformat ascii 1.0\ncomment made by test_ply_stl\nelement vertex " +
              std::to_string(m.positions.size()) +
              "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
              std::to_string(m.faces.size()) +
              "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const glm::vec3& p : m.positions)
    out += text(p.x) + " " + text(p.y) + " " + text(p.z) + "\n";
  for (const auto& f : m.faces)
    out += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           "\n";
  return out;
}

Bytes binary_ply(const TestMesh& m, bool big_endian) {
  Bytes out =
      std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\nelement vertex " + std::to_string(m.positions.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
      std::to_string(m.faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const glm::vec3& p : m.positions)
    for (float v : {p.x, p.y, p.z}) put(out, v, big_endian);
  for (const auto& f : m.faces) {
    put(out, uint8_t(3));
    for (int i : f) put(out, int32_t(i), big_endian);
  }
  return out;
}

Bytes ascii_stl(const TestMesh& m, const std::string& eol = "\n", bool final_newline = true) {
  Bytes out = "solid test" + eol;
  for (const auto& f : m.faces) {
    out += "  facet normal 0 0 0" + eol + "    outer loop" + eol;
    for (int i : f) {
      const glm::vec3& p = m.positions[size_t(i)];
      out += "      vertex " + text(p.x) + " " + text(p.y) + " " + text(p.z) + eol;
    }
    out += "    endloop" + eol + "  endfacet" + eol;
  }
  out += "endsolid test";
  if (final_newline) out += eol;
  return out;
}

Bytes binary_stl(const TestMesh& m, const std::string& header = "binary STL from test_ply_stl") {
  Bytes out = header;
  out.resize(80, ' ');
  put(out, uint32_t(m.faces.size()));
  for (const auto& f : m.faces) {
    for (int k = 0; k < 3; ++k) put(out, 0.0f);  // normals: ignored
    for (int i : f) {
      const glm::vec3& p = m.positions[size_t(i)];
      put(out, p.x);
      put(out, p.y);
      put(out, p.z);
    }
    put(out, uint16_t(0x2020));  // a non-zero attribute word, as teapot.stl has
  }
  return out;
}

Bytes obj_text(const TestMesh& m) {
  Bytes out;
  for (const glm::vec3& p : m.positions)
    out += "v " + text(p.x) + " " + text(p.y) + " " + text(p.z) + "\n";
  for (const auto& f : m.faces)
    out += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
           std::to_string(f[2] + 1) + "\n";
  return out;
}

// The triangles of a MeshFile as corner positions, in order.
std::vector<std::array<glm::vec3, 3>> triangle_positions(const MeshFile& m) {
  std::vector<std::array<glm::vec3, 3>> out;
  for (size_t t = 0; t + 2 < m.corners.size(); t += 3)
    out.push_back({m.positions[size_t(m.corners[t].position)],
                   m.positions[size_t(m.corners[t + 1].position)],
                   m.positions[size_t(m.corners[t + 2].position)]});
  return out;
}

bool same_bits(const std::vector<std::array<glm::vec3, 3>>& a,
               const std::vector<std::array<glm::vec3, 3>>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
}

MeshFile ply(const Bytes& bytes, Diagnostics& diagnostics, const Limits& limits = {}) {
  return parse_ply(bytes, "t.ply", limits, diagnostics);
}
MeshFile ply(const Bytes& bytes) {
  Diagnostics diagnostics;
  MeshFile m = ply(bytes, diagnostics);
  EXPECT_TRUE(diagnostics.warnings().empty()) << diagnostics.warnings().front();
  return m;
}
MeshFile stl(const Bytes& bytes, const Limits& limits = {}) {
  Diagnostics diagnostics;
  MeshFile m = parse_stl(bytes, "t.stl", limits, diagnostics);
  EXPECT_TRUE(diagnostics.warnings().empty()) << diagnostics.warnings().front();
  return m;
}

// The message of the InputError that loading `bytes` (named `name`) throws, or "" when none.
std::string error_of(const std::string& name, const Bytes& bytes, const Limits& limits = {},
                     bool strict = false) {
  Diagnostics diagnostics(strict);
  try {
    if (fs::path(name).extension() == ".stl")
      parse_stl(bytes, name, limits, diagnostics);
    else
      parse_ply(bytes, name, limits, diagnostics);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The PLY header for vertices with x y z (float) and faces with a uchar/int index list.
Bytes ply_header(const std::string& format, int vertices, int faces,
                 const std::string& extra = "") {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(faces) + "\nproperty list uchar int vertex_indices\n" + extra +
         "end_header\n";
}

const char kTriangleBody[] = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

// ---------------------------------------------------------------------------------------------
// One mesh, six forms

TEST(PlyStl, EveryFormGivesTheSameTrianglesToTheBit) {
  const TestMesh mesh = octahedron();
  Diagnostics diagnostics;
  const MeshFile reference = parse_obj(obj_text(mesh), "t.obj", Limits{}, diagnostics);
  ASSERT_EQ(reference.corners.size(), mesh.faces.size() * 3);
  const auto expected = triangle_positions(reference);
  const std::map<std::string, MeshFile> forms = {
      {"ascii ply", ply(ascii_ply(mesh))},
      {"binary little-endian ply", ply(binary_ply(mesh, false))},
      {"binary big-endian ply", ply(binary_ply(mesh, true))},
      {"ascii stl", stl(ascii_stl(mesh))},
      {"binary stl", stl(binary_stl(mesh))}};
  for (const auto& [name, model] : forms) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(same_bits(triangle_positions(model), expected));
    EXPECT_EQ(model.positions.size(), mesh.positions.size());  // STL corners welded
    EXPECT_EQ(model.triangle_material, std::vector<int>(mesh.faces.size(), -1));
    EXPECT_TRUE(model.materials.empty());
    EXPECT_EQ(model.object_count, 1);
    EXPECT_TRUE(model.colors.empty());
    EXPECT_TRUE(model.normals.empty());
    EXPECT_TRUE(model.uvs.empty());
    for (const MeshCorner& c : model.corners) {
      EXPECT_EQ(c.normal, -1);
      EXPECT_EQ(c.uv, -1);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// PLY attributes

TEST(PlyLoader, ByteColoursAreSrgbDecodedAndFloatColoursKept) {
  const MeshFile bytes =
      ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
          "property uchar alpha\nelement face 1\nproperty list uchar int vertex_indices\n"
          "end_header\n0 0 0 255 128 0 7\n1 0 0 0 255 10 255\n0 1 0 128 128 128 0\n3 0 1 2\n");
  ASSERT_EQ(bytes.colors.size(), 3u);
  EXPECT_EQ(bytes.colors[0].r, 1.0f);
  EXPECT_NEAR(bytes.colors[0].g, 0.2158605f, 1e-7);
  EXPECT_EQ(bytes.colors[0].b, 0.0f);
  EXPECT_NEAR(bytes.colors[1].b, 10 / 255.0 / 12.92, 1e-7);  // the linear segment
  EXPECT_EQ(bytes.colors[2], glm::vec3(bytes.colors[0].g));

  // Floats (and doubles) are linear already, kept as they are; binary, with r g b names.
  Bytes binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty float r\nproperty float g\n"
      "property double b\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  const float values[3][5] = {{0, 0, 0, 0.25f, 0.5f}, {1, 0, 0, 0.1f, 0.2f}, {0, 1, 0, 1, 0}};
  const double blues[3] = {0.75, 0.3, 0.0};
  for (int v = 0; v < 3; ++v) {
    for (float f : values[v]) put(binary, f);
    put(binary, blues[v]);
  }
  put(binary, uint8_t(3));
  for (uint32_t i : {0u, 1u, 2u}) put(binary, i);
  const MeshFile reals = ply(binary);
  ASSERT_EQ(reals.colors.size(), 3u);
  EXPECT_EQ(reals.colors[0], glm::vec3(0.25f, 0.5f, 0.75f));
  EXPECT_EQ(reals.colors[1], glm::vec3(0.1f, 0.2f, float(0.3)));
  EXPECT_EQ(reals.colors[2], glm::vec3(1, 0, 0));

  // diffuse_red/green/blue are a colour too; float values outside 0..1 are a warning.
  Diagnostics diagnostics;
  const MeshFile diffuse = ply(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float diffuse_red\nproperty float diffuse_green\n"
      "property float diffuse_blue\nend_header\n0 0 0 0.5 0.5 0.5\n1 0 0 255 0 0\n0 1 0 0 0 0\n",
      diagnostics);
  ASSERT_EQ(diffuse.colors.size(), 3u);
  EXPECT_EQ(diffuse.colors[1].r, 255.0f);
  ASSERT_EQ(diagnostics.warnings().size(), 1u);
  EXPECT_TRUE(contains(diagnostics.warnings()[0],
                       "t.ply: vertex 1: float colour (255, 0, 0) "
                       "outside 0..1"))
      << diagnostics.warnings()[0];
  EXPECT_TRUE(diffuse.corners.empty());
  EXPECT_EQ(diffuse.object_count, 0);
}

TEST(PlyLoader, UvsUnderEachOfTheirNames) {
  for (const auto& [u, v] : std::vector<std::pair<std::string, std::string>>{
           {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}}) {
    SCOPED_TRACE(u + " " + v);
    const MeshFile m =
        ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
            "property float y\nproperty float z\nproperty float " +
            u + "\nproperty float " + v +
            "\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0 0.25 0.5\n1 0 0 1 0\n0 1 0 0 1\n3 2 1 0\n");
    ASSERT_EQ(m.uvs.size(), 3u);
    EXPECT_EQ(m.uvs[0], glm::vec2(0.25f, 0.5f));
    EXPECT_EQ(m.uvs[2], glm::vec2(0, 1));
    ASSERT_EQ(m.corners.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.corners[size_t(k)].position, 2 - k);
      EXPECT_EQ(m.corners[size_t(k)].uv, 2 - k);
      EXPECT_EQ(m.corners[size_t(k)].normal, -1);
    }
  }
}

TEST(PlyLoader, NormalsAndBigEndianDoubles) {
  Bytes b =
      "ply\nformat binary_big_endian 1.0\ncomment doubles, big-endian\nobj_info x\n"
      "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
      "property double nx\nproperty double ny\nproperty double nz\n"
      "element face 1\nproperty list uchar ushort vertex_index\nend_header\n";
  const double v[4][6] = {{0.1, 0.2, 0.3, 0, 0, 1},
                          {1e-3, -2.5, 1e6, 0, 1, 0},
                          {-0.0, 123.456, 7, 1, 0, 0},
                          {3, 2, 1, 0.6, 0.8, 0}};
  for (const auto& row : v)
    for (double d : row) put(b, d, true);
  put(b, uint8_t(4));
  for (uint16_t i : {0, 1, 2, 3}) put(b, i, true);
  const MeshFile m = ply(b);
  ASSERT_EQ(m.positions.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(m.positions[size_t(i)], glm::vec3(float(v[i][0]), float(v[i][1]), float(v[i][2])));
    EXPECT_EQ(m.normals[size_t(i)], glm::vec3(float(v[i][3]), float(v[i][4]), float(v[i][5])));
  }
  EXPECT_TRUE(std::signbit(m.positions[2].x));
  // The quad (not planar, and concave in its best-fit plane: ear-clipped), as two triangles
  // whose corners carry their vertex's normal.
  ASSERT_EQ(m.corners.size(), 6u);
  std::set<int> used;
  for (const MeshCorner& c : m.corners) {
    EXPECT_EQ(c.normal, c.position);
    EXPECT_EQ(c.uv, -1);
    used.insert(c.position);
  }
  EXPECT_EQ(used, (std::set<int>{0, 1, 2, 3}));
}

TEST(PlyLoader, PolygonsAreFanTriangulatedAndIntTypesRead) {
  // A pentagon, any integer type for the count and the index, int coordinates, CRLF header.
  const MeshFile m =
      ply("ply\r\nformat ascii 1.0\r\nelement vertex 5\r\nproperty short x\r\nproperty int8 y\r\n"
          "property uint z\r\nelement face 1\r\nproperty list int32 uint8 vertex_indices\r\n"
          "end_header\r\n0 0 0\r\n2 0 0\r\n3 2 0\r\n1 3 0\r\n-1 2 4000000000\r\n5 0 1 2 3 4\r\n");
  ASSERT_EQ(m.corners.size(), 9u);
  const int expected[9] = {0, 1, 2, 0, 2, 3, 0, 3, 4};
  for (int k = 0; k < 9; ++k) EXPECT_EQ(m.corners[size_t(k)].position, expected[k]);
  EXPECT_EQ(m.positions[4], glm::vec3(-1, 2, 4e9f));
  EXPECT_EQ(m.triangle_material.size(), 3u);
}

TEST(PlyLoader, UnknownElementsAndPropertiesAreSkippedListsIncluded) {
  // Extra vertex properties (a list among them), face properties around the index list, and
  // elements before, between and after vertex and face, with lists of their own.
  const std::string header =
      "element camera 1\nproperty float view_px\nproperty list uchar int tags\n"
      "element vertex 3\nproperty float confidence\nproperty float x\nproperty list short "
      "double weights\nproperty float y\nproperty float z\nproperty uchar intensity\n"
      "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
      "element face 2\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
      "property list int float extra\nproperty double area\n"
      "element material 1\nproperty list uint uchar name\nproperty float ambient\n";
  const Bytes ascii = "ply\nformat ascii 1.0\n" + header +
                      "end_header\n0.5 3 7 8 9\n"
                      "0.9 0 2 0.5 0.5 0 0 7\n0.8 1 0 0 0 255\n0.7 0 1 0.25 1 0 0\n"
                      "0 1\n1 2\n"
                      "1 3 0 1 2 0 1.5\n0 3 2 1 0 2 -1 1 7\n"
                      "3 65 66 67 0.25\n";
  const MeshFile a = ply(ascii);
  ASSERT_EQ(a.positions.size(), 3u);
  EXPECT_EQ(a.positions[1], glm::vec3(1, 0, 0));
  EXPECT_EQ(a.positions[2], glm::vec3(0, 1, 0));
  ASSERT_EQ(a.corners.size(), 6u);
  EXPECT_EQ(a.corners[3].position, 2);

  Bytes binary = "ply\nformat binary_little_endian 1.0\n" + header + "end_header\n";
  put(binary, 0.5f);
  put(binary, uint8_t(2));
  put(binary, int32_t(7));
  put(binary, int32_t(8));
  const float vertices[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (int v = 0; v < 3; ++v) {
    put(binary, 0.9f);
    put(binary, vertices[v][0]);
    put(binary, int16_t(v));  // v weights
    for (int w = 0; w < v; ++w) put(binary, 0.5);
    put(binary, vertices[v][1]);
    put(binary, vertices[v][2]);
    put(binary, uint8_t(200));
  }
  for (int e = 0; e < 4; ++e) put(binary, int32_t(e % 3));
  for (int f = 0; f < 2; ++f) {
    put(binary, uint8_t(1));
    put(binary, uint8_t(3));
    for (int i : {0, 1, 2}) put(binary, int32_t(f == 0 ? i : 2 - i));
    put(binary, int32_t(f));
    if (f) put(binary, 1.0f);
    put(binary, 1.5);
  }
  put(binary, uint32_t(3));
  binary += "abc";
  put(binary, 0.25f);
  const MeshFile b = ply(binary);
  EXPECT_TRUE(same_bits(triangle_positions(a), triangle_positions(b)));
}

TEST(PlyLoader, TrailingDataIsAWarningAndAnErrorUnderStrict) {
  const Bytes ascii = ply_header("ascii", 3, 1) + kTriangleBody + "\n  \n7 7\n";
  Diagnostics diagnostics;
  ply(ascii, diagnostics);
  ASSERT_EQ(diagnostics.warnings().size(), 1u);
  EXPECT_EQ(diagnostics.warnings()[0], "t.ply:16: data after the last element ignored");
  EXPECT_EQ(error_of("t.ply", ascii, {}, true), "t.ply:16: data after the last element ignored");
  // Whitespace after the last record is fine.
  ply(ply_header("ascii", 3, 1) + kTriangleBody + "\n\n \t\n");

  Bytes binary = binary_ply(octahedron(), false) + "xy";
  Diagnostics binary_diagnostics;
  ply(binary, binary_diagnostics);
  ASSERT_EQ(binary_diagnostics.warnings().size(), 1u);
  EXPECT_EQ(binary_diagnostics.warnings()[0], "t.ply: 2 bytes after the last element ignored");
}

TEST(PlyLoader, PartialGroupsAndStripsWarn) {
  Diagnostics diagnostics;
  const MeshFile m =
      ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nproperty float nx\nproperty float ny\nproperty float u\n"
          "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
          "0 0 0 1 0 0.5\n1 0 0 1 0 0.5\n0 1 0 1 0 0.5\n4 0 1 2 0\n",
          diagnostics);
  EXPECT_TRUE(m.normals.empty());
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_TRUE(m.corners.empty());
  ASSERT_EQ(diagnostics.warnings().size(), 3u);
  EXPECT_TRUE(contains(diagnostics.warnings()[0], "t.ply:10: element 'tristrips'"));
  EXPECT_TRUE(contains(diagnostics.warnings()[1],
                       "t.ply:3: the vertex element has only part of "
                       "the group that begins with 'nx'"));
  EXPECT_TRUE(contains(diagnostics.warnings()[2], "'u'"));
}

// ---------------------------------------------------------------------------------------------
// STL forms

TEST(StlLoader, BinaryWhoseHeaderBeginsWithSolid) {
  const TestMesh mesh = octahedron();
  const MeshFile m = stl(binary_stl(mesh, "solid looks_like_ascii"));
  EXPECT_TRUE(same_bits(triangle_positions(m), triangle_positions(stl(binary_stl(mesh)))));
  EXPECT_EQ(m.corners.size(), 24u);
  // Leading whitespace before "solid" in a binary header changes nothing either.
  EXPECT_EQ(stl(binary_stl(mesh, "  solid x")).corners.size(), 24u);
}

TEST(StlLoader, AsciiWithCrlfNoFinalNewlineSeveralSolidsAndAnyCase) {
  const TestMesh mesh = octahedron();
  const auto expected = triangle_positions(stl(binary_stl(mesh)));
  EXPECT_TRUE(same_bits(triangle_positions(stl(ascii_stl(mesh, "\r\n", false))), expected));
  EXPECT_TRUE(same_bits(triangle_positions(stl(ascii_stl(mesh, "\n", false))), expected));

  // Two solids (the second with no name, `endsolid` without a name), upper-case keywords,
  // tabs, a leading '+' and 3-digit exponents as CAD exporters write them.
  const Bytes two =
      "solid first\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nendsolid first\n"
      "SOLID\r\n\tFACET NORMAL 0.000000e+000 0 -1\r\n\tOUTER LOOP\r\n"
      "\t\tVERTEX +1.000000e+000 0.000000e+000 0\r\n\t\tVERTEX 0 1 0\r\n"
      "\t\tVERTEX 1.0e+000 1.0e+000 0\r\n\tENDLOOP\r\n\tENDFACET\r\nENDSOLID";
  const MeshFile m = stl(two);
  ASSERT_EQ(m.corners.size(), 6u);
  EXPECT_EQ(m.positions.size(), 4u);  // the shared edge welded
  EXPECT_EQ(m.corners[3].position, 1);
  EXPECT_EQ(m.corners[4].position, 2);
  EXPECT_EQ(m.positions[3], glm::vec3(1, 1, 0));
  EXPECT_EQ(m.object_count, 2);
}

TEST(StlLoader, WeldingIsByExactBits) {
  // +0 and -0 differ in their bits, so they stay two positions; equal bits are one.
  const Bytes text =
      "solid s\nfacet normal nan nan nan\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 0\nouter loop\nvertex -0 0 0\n"
      "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
  const MeshFile m = stl(text);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.corners[3].position, 3);
  EXPECT_EQ(m.corners[4].position, 1);
}

// ---------------------------------------------------------------------------------------------
// Hostile files

struct Hostile {
  std::string name;  // what the case is
  std::string file;  // its name, .ply or .stl
  Bytes bytes;
  std::string error;  // expected within the message, after "FILE"
};

Bytes random_bytes(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  Bytes out(n, '\0');
  for (char& c : out) c = char(rng());
  return out;
}

std::vector<Hostile> hostile_cases() {
  const TestMesh mesh = octahedron();
  const Bytes le = binary_ply(mesh, false);
  const Bytes be = binary_ply(mesh, true);
  std::vector<Hostile> cases;
  auto add = [&](std::string name, std::string file, Bytes bytes, std::string error) {
    cases.push_back({std::move(name), std::move(file), std::move(bytes), std::move(error)});
  };
  // ---- PLY
  add("empty PLY", "e.ply", "", "e.ply: empty file");
  add("no ply magic", "m.ply", "format ascii 1.0\nend_header\n", "m.ply:1: not a PLY file");
  add("random binary PLY", "r.ply", random_bytes(4096, 1), "r.ply:1: not a PLY file");
  add("bad format line", "f.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n",
      "f.ply:2: unknown format 'binary_middle_endian'");
  add("format version 2.0", "f.ply", "ply\nformat ascii 2.0\nend_header\n",
      "f.ply:2: unsupported PLY version '2.0'");
  add("no format line", "f.ply", "ply\nelement vertex 0\nproperty float x\nend_header\n",
      "f.ply:4: the header has no format line");
  {
    const Bytes header = ply_header("ascii", 3, 1);
    add("missing end_header", "h.ply", header.substr(0, header.find("end_header")),
        "h.ply:8: the file ends inside the header (no end_header)");
  }
  add("header over 64 KiB", "h.ply", "ply\nformat ascii 1.0\n" + std::string(70000, 'c'),
      "h.ply: no end_header in the first 65536 bytes");
  add("header without a vertex element", "v.ply",
      "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\n"
      "end_header\n",
      "v.ply:5: the header declares no vertex element");
  add("vertex element without z", "z.ply",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "end_header\n0 0\n",
      "z.ply:3: the vertex element has no 'z' property");
  add("unknown property type", "t.ply",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property half z\nend_header\n0 0 0\n",
      "t.ply:6: unknown property type 'half'");
  add("unknown header keyword", "k.ply", "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n",
      "k.ply:3: unknown header keyword 'elemnt'");
  add("element count not a number", "c.ply", "ply\nformat ascii 1.0\nelement vertex -3\n",
      "c.ply:3: element count '-3' is not a whole number");
  add("float list count type", "c.ply",
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nelement face 0\nproperty list float int vertex_indices\nend_header\n",
      "c.ply:8: a list count must be of an integer type, not float");
  {
    Bytes b = ply_header("binary_little_endian", 0, 0) + "\x01\x02";
    b.replace(b.find("vertex 0"), 8, "vertex 1099511627776");
    add("2^40 vertices in a tiny binary file", "big.ply", b,
        "big.ply:3: element 'vertex' declares 1099511627776 records of at least 12 bytes each, "
        "more than the 2 bytes after the header hold");
  }
  add("truncated binary little-endian", "t.ply", le.substr(0, le.size() - 5),
      "t.ply: face 7: a list of 3 ints needs 12 bytes, only 7 are left (truncated)");
  add("truncated binary big-endian in the vertices", "t.ply", be.substr(0, 180),
      "t.ply:3: element 'vertex' declares 6 records of at least 12 bytes each");
  {
    // Quads: more bytes than the 3 corners a face must have, so the size check passes and the
    // walk over the list counts finds the end.
    Bytes b = ply_header("binary_little_endian", 4, 2) + Bytes(48, '\0');
    for (int f = 0; f < 2; ++f) {
      put(b, uint8_t(4));
      for (int i : {0, 1, 2, 3}) put(b, int32_t(i));
    }
    add("truncated binary quads", "t.ply", b.substr(0, b.size() - 5),
        "t.ply: face 1: a list of 4 ints needs 16 bytes, only 11 are left (truncated)");
    // A face element first, its quad longer than the 13 bytes assumed, then vertices cut short.
    Bytes c =
        "ply\nformat binary_big_endian 1.0\nelement face 1\nproperty list uchar int "
        "vertex_indices\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
        "z\nend_header\n";
    put(c, uint8_t(4));
    for (int i : {0, 1, 2, 0}) put(c, int32_t(i), true);
    c += Bytes(33, '\0');
    add("truncated binary inside a vertex", "t.ply", c,
        "t.ply: vertex 2: the file ends inside this record (33 bytes of 3 vertex records of 12 "
        "bytes are left: truncated)");
  }
  add("truncated ASCII", "t.ply",
      ply_header("ascii", 3, 2) + "0.25 0.5 0.75\n1.5 0 0\n0 1.5 0\n3 0 1 2\n",
      "t.ply:14: face 1: the file ends after 1 of the 2 face records (truncated)");
  add("vertex index out of range (ASCII)", "i.ply",
      ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n",
      "i.ply:13: face 0: vertex index 5 out of range (3 vertices)");
  {
    Bytes b = ply_header("binary_little_endian", 3, 18);
    for (int i = 0; i < 9; ++i) put(b, 0.0f);
    for (int f = 0; f < 18; ++f) {
      put(b, uint8_t(3));
      for (int i : {0, 1, f == 17 ? 5000 : 2}) put(b, int32_t(i));
    }
    add("vertex index out of range (binary)", "i.ply", b,
        "i.ply: face 17: vertex index 5000 out of range (3 vertices)");
  }
  add("negative vertex index", "n.ply",
      ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
      "n.ply:13: face 0: vertex index -1 is negative");
  {
    Bytes b =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty "
        "float y\nproperty float z\nelement face 1\nproperty list char int vertex_indices\n"
        "end_header\n" +
        Bytes(36, '\0');
    put(b, int8_t(-1));
    b += Bytes(12, '\0');
    add("negative list count (binary)", "l.ply", b, "l.ply: face 0: list count -1 is negative");
  }
  add("negative list count (ASCII)", "l.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
      "float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
      "0 1 0\n-1 0 1 2\n",
      "l.ply:13: face 0: list count -1 is negative");
  {
    Bytes b = ply_header("binary_little_endian", 3, 1);
    b.replace(b.find("uchar int"), 9, "int int");
    b += Bytes(36, '\0');
    put(b, int32_t(2000000000));
    b += Bytes(12, '\0');
    add("absurd list count (binary)", "l.ply", b,
        "l.ply: face 0: a face of 2000000000 corners is more than 8000000 triangles, over the "
        "triangle limit");
    Bytes w =
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty "
        "float y\nproperty list int float weights\nproperty float z\nend_header\n" +
        Bytes(8, '\0');
    put(w, int32_t(2000000000));
    w += Bytes(8, '\0');
    add("absurd list count in a skipped list", "l.ply", w,
        "l.ply: vertex 0: a list of 2000000000 floats needs 8000000000 bytes, only 8 are left "
        "(truncated)");
  }
  add("list count 1", "l.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n1 0\n",
      "l.ply:13: face 0: a face needs at least 3 corners, this one has 1");
  add("list count 2", "l.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
      "l.ply:13: face 0: a face needs at least 3 corners, this one has 2");
  add("NaN coordinate (ASCII)", "n.ply",
      ply_header("ascii", 3, 1) + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
      "n.ply:11: vertex 1: y is not a finite number (nan)");
  {
    Bytes b = ply_header("binary_little_endian", 3, 1) + Bytes(20, '\0');
    put(b, std::numeric_limits<float>::infinity());
    b += Bytes(12, '\0');
    put(b, uint8_t(3));
    b += Bytes(12, '\0');
    add("infinite coordinate (binary)", "n.ply", b,
        "n.ply: vertex 1: z is not a finite number (inf)");
  }
  add("double beyond float range", "d.ply",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
      "property double z\nend_header\n1e300 0 0\n",
      "d.ply:8: vertex 0: x = 1e+300 is beyond the range of a float");
  add("too few values on a line", "v.ply",
      ply_header("ascii", 3, 1) + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
      "v.ply:11: vertex 1: the line ends before the last value the header declares");
  add("too many values on a line", "v.ply",
      ply_header("ascii", 3, 1) + "0 0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      "v.ply:10: vertex 0: '0' after the last value the header declares");
  add("not a number", "v.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1,5 0\n3 0 1 2\n",
      "v.ply:12: vertex 2: '1,5' is not a number");
  add("uchar count 256", "v.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n256 0 1 2\n",
      "v.ply:13: face 0: 256 is out of the range of a uchar");
  add("face without vertex_indices", "f.ply",
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int corners\nend_header\n3 0 0 0\n",
      "f.ply:7: the face element has no vertex_indices (or vertex_index) list");
  add("float vertex indices", "f.ply",
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nelement face 0\nproperty list uchar float vertex_indices\nend_header\n",
      "f.ply:8: 'vertex_indices' must list whole numbers, not float");
  add("property declared twice", "p.ply",
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float x\nend_header\n",
      "p.ply:5: property 'x' declared twice in element 'vertex'");
  // ---- STL
  add("empty STL", "e.stl", "", "e.stl: empty file");
  add("random binary STL", "r.stl", random_bytes(3001, 2),
      "r.stl: neither ASCII STL (no 'solid') nor binary STL (84 + 50 × N bytes; this file has N "
      "=");
  add("short non-STL", "s.stl", "hello",
      "s.stl: neither ASCII STL (no 'solid') nor binary STL "
      "(84 + 50 × N bytes; this file has only 5 bytes)");
  {
    const Bytes b = binary_stl(mesh);
    add("binary STL count mismatch", "c.stl", b.substr(0, b.size() - 1),
        "c.stl: neither ASCII STL (no 'solid') nor binary STL (84 + 50 × N bytes; this file has "
        "N = 8 facets declared, which needs 484 bytes, but 483 bytes)");
    const Bytes s = binary_stl(mesh, "solid truncated");
    add("binary STL with a solid header, truncated", "c.stl", s.substr(0, s.size() - 10),
        "the file begins with 'solid' but holds binary bytes, and is not binary STL (84 + 50 × N "
        "bytes; this file has N = 8 facets declared, which needs 484 bytes, but 474 bytes) "
        "either");
    Bytes nan = b;
    const float not_a_number = std::nanf("");
    std::memcpy(&nan[84 + 50 * 5 + 12 * 2 + 4], &not_a_number, 4);
    add("NaN in binary STL", "n.stl", nan, "n.stl: facet 5: vertex 1 (");
  }
  const Bytes facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n";
  add("ASCII STL missing endloop", "a.stl", "solid s\n" + facet + "endfacet\nendsolid s\n",
      "a.stl:7: expected 'endloop' after the third vertex, found 'endfacet'");
  add("vertex with 2 numbers", "a.stl",
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n",
      "a.stl:5: 'vertex' takes 3 numbers, this line has 2");
  add("more than 3 vertices in a loop", "a.stl",
      "solid s\n" + facet + "vertex 1 1 0\nendloop\nendfacet\nendsolid\n",
      "a.stl:7: a loop with more than 3 vertices");
  add("endloop after 2 vertices", "a.stl",
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
      "a.stl:6: 'endloop' after 2 vertices: a facet needs 3");
  add("ASCII STL without endsolid", "a.stl", "solid s\n" + facet + "endloop\nendfacet\n",
      "a.stl:8: the file ends inside a solid, before its 'endsolid' (truncated?)");
  add("ASCII STL cut in a facet", "a.stl", "solid s\n" + facet,
      "a.stl:6: the file ends inside a facet");
  add("NaN vertex in ASCII STL", "a.stl",
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 nan 0\n",
      "a.stl:4: 'nan' is not a finite number");
  add("garbage after endsolid", "a.stl",
      "solid s\n" + facet + "endloop\nendfacet\nendsolid\ngarbage\n",
      "a.stl:10: expected 'solid' or the end of the file, found 'garbage'");
  add("facet without normal", "a.stl", "solid s\nfacet 0 0 1\n",
      "a.stl:2: 'facet' must be followed by 'normal'");
  return cases;
}

TEST(PlyStlHostile, EveryCaseIsAOneLineInputErrorNamingTheFile) {
  const std::vector<Hostile> cases = hostile_cases();
  ASSERT_GE(cases.size(), 30u);
  for (const Hostile& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string error = error_of(c.file, c.bytes);
    ASSERT_FALSE(error.empty()) << "no error";
    std::cout << "  " << c.name << ": " << error << "\n";
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(error.rfind(c.file, 0), 0u) << error;
    EXPECT_TRUE(contains(error, c.error)) << "expected: " << c.error << "\n     got: " << error;
  }
}

// From a file, through load_ply/load_stl, the path is the one given.
TEST(PlyStlHostile, LoadFromAFileNamesItsPath) {
  const std::string dir = facet::test::scratch_dir("ply_stl_load");
  const std::string ply_path = write_file(dir, "sub/bad.ply", "ply\nformat ascii 1.0\n");
  const std::string stl_path = write_file(dir, "sub/bad.stl", "solid\nfacet\n");
  Diagnostics diagnostics;
  try {
    load_ply(ply_path, Limits{}, diagnostics);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              ply_path + ":2: the file ends inside the header (no end_header)");
  }
  try {
    load_stl(stl_path, Limits{}, diagnostics);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), stl_path + ":2: 'facet' must be followed by 'normal'");
  }
  const std::string good = write_file(dir, "good.PLY", ascii_ply(octahedron()));
  EXPECT_EQ(load_ply(good, Limits{}, diagnostics).corners.size(), 24u);
}

// A header claiming 2^40 vertices (and as many faces) in a 200-byte file is refused from the
// header: what the refusal may allocate is the header's own small strings, nowhere near the
// 12 TiB the vertices would take (or even 1 KiB per claimed million).
TEST(PlyStlHostile, HugeCountsInATinyFileAllocateAlmostNothing) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    const Bytes bytes = "ply\nformat " + std::string(format) +
                        " 1.0\nelement vertex 1099511627776\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1099511627776\nproperty list uchar int "
                        "vertex_indices\nend_header\n" +
                        Bytes(40, '\x01');
    ASSERT_LT(bytes.size(), 300u);
    Diagnostics diagnostics;
    facet::test::Counting counting;
    try {
      parse_ply(bytes, "big.ply", Limits{}, diagnostics);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_TRUE(contains(e.what(), "declares 1099511627776 records")) << e.what();
    }
    const facet::test::AllocationCount allocated = counting.count();
    EXPECT_LT(allocated.bytes, 16u << 10);
  }
}

// The triangle limit: binary PLY and STL are refused before any corner is allocated (from the
// list counts or the facet count), ASCII while parsing, before the corners pass the limit.
TEST(PlyStlHostile, TriangleLimitIsALimitError) {
  Limits limits;
  limits.max_triangles = 5;  // the octahedron has 8
  const TestMesh mesh = octahedron();
  auto limit_error = [&](const std::string& name, const Bytes& bytes) {
    Diagnostics diagnostics;
    try {
      if (fs::path(name).extension() == ".stl")
        parse_stl(bytes, name, limits, diagnostics);
      else
        parse_ply(bytes, name, limits, diagnostics);
    } catch (const LimitError& e) {
      return std::string(e.what());
    } catch (const InputError& e) {
      return "not a LimitError: " + std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(limit_error("a.ply", ascii_ply(mesh)),
            "a.ply:8: 8 faces, over the triangle limit of 5");
  EXPECT_EQ(limit_error("b.stl", binary_stl(mesh)),
            "b.stl: 8 facets, over the triangle limit of 5");
  EXPECT_EQ(limit_error("a.stl", ascii_stl(mesh)),
            "a.stl:43: more than 5 facets, over the triangle limit");
  // Polygons: 2 faces of 4 and 5 corners = 5 triangles passes, one more corner does not.
  const Bytes polygons = ply_header("ascii", 6, 2) +
                         "0 0 0\n1 0 0\n1 1 0\n0 1 0\n-1 1 0\n-1 0 0\n4 0 1 2 3\n5 0 2 3 4 5\n";
  Diagnostics diagnostics;
  EXPECT_EQ(parse_ply(polygons, "p.ply", limits, diagnostics).corners.size(), 15u);
  Bytes more = polygons;
  more.replace(more.rfind("5 0 2"), 5, "6 0 1 2");
  EXPECT_EQ(limit_error("p.ply", more),
            "p.ply:17: face 1: more than 5 triangles, over the "
            "triangle limit");
  // Binary: 10^5 faces, refused by the walk over the list counts with only the header's
  // allocations (the mesh would take 3.6 MB of corners).
  Bytes binary = ply_header("binary_little_endian", 3, 100000) + Bytes(36, '\0');
  for (int f = 0; f < 100000; ++f) {
    put(binary, uint8_t(3));
    binary += Bytes(12, '\0');
  }
  limits.max_triangles = 50000;
  {
    facet::test::Counting counting;
    EXPECT_EQ(limit_error("w.ply", binary),
              "w.ply:7: 100000 faces, over the triangle limit of 50000");
    EXPECT_LT(counting.count().bytes, 16u << 10);
  }
  // Quads in a file whose face count is within the limit: the walk counts the triangles.
  limits.max_triangles = 100000;
  Bytes quads = ply_header("binary_little_endian", 4, 60000) + Bytes(48, '\0');
  for (int f = 0; f < 60000; ++f) {
    put(quads, uint8_t(4));
    quads += Bytes(16, '\0');
  }
  {
    facet::test::Counting counting;
    EXPECT_EQ(limit_error("q.ply", quads),
              "q.ply: face 50000: more than 100000 triangles, over the triangle limit");
    EXPECT_LT(counting.count().bytes, 16u << 10);
  }
}

// ---------------------------------------------------------------------------------------------
// The shared assets

TEST(PlyStlAssets, EveryPlyAndStlLoadsWithItsDocumentedTriangleCount) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  // From each folder's SOURCE.md: triangles, vertices (PLY: the element count; STL: distinct
  // positions, welded), and whether the file has normals and colours.
  struct Expected {
    size_t triangles, positions;
    bool normals, colors;
  };
  const std::map<std::string, Expected> expected = {
      {"ply_scans/frag_115.ply", {127229, 64365, true, true}},
      {"ply_scans/screwdriver.ply", {13574, 6789, false, false}},
      {"ply_stanford_bunny/bun_zipper.ply", {69451, 35947, false, false}},
      {"ply_stanford_bunny/bun_zipper_res2.ply", {16301, 8171, false, false}},
      {"ply_stanford_bunny/bun_zipper_res3.ply", {3851, 1889, false, false}},
      {"ply_stanford_bunny/bun_zipper_res4.ply", {948, 453, false, false}},
      {"stl_models/teapot.stl", {894, 480, false, false}},
      {"stl_models/idler_riser.STL", {1572, 3499 - 480 - 2216, false, false}},
      {"stl_models/1002_tray_bottom.STL", {4520, 2216, false, false}},
  };
  size_t found = 0;
  for (const char* folder : {"ply_scans", "ply_stanford_bunny", "stl_models"}) {
    const fs::path dir = facet::test::shared_path(std::string("assets/") + folder);
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::string extension = entry.path().extension().string();
      for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (extension != ".ply" && extension != ".stl") continue;
      const std::string relative = std::string(folder) + "/" + entry.path().filename().string();
      SCOPED_TRACE(relative);
      Diagnostics diagnostics;
      const MeshFile m = extension == ".ply"
                             ? load_ply(entry.path().string(), Limits{}, diagnostics)
                             : load_stl(entry.path().string(), Limits{}, diagnostics);
      std::cout << "  " << relative << ": " << m.corners.size() / 3 << " triangles, "
                << m.positions.size() << " positions, " << m.normals.size() << " normals, "
                << m.colors.size() << " colours\n";
      EXPECT_TRUE(diagnostics.warnings().empty()) << diagnostics.warnings().front();
      const auto it = expected.find(relative);
      ASSERT_NE(it, expected.end()) << "a PLY/STL asset this test does not know";
      ++found;
      const Expected& e = it->second;
      EXPECT_EQ(m.corners.size(), 3 * e.triangles);
      EXPECT_EQ(m.triangle_material.size(), e.triangles);
      EXPECT_EQ(m.positions.size(), e.positions);
      EXPECT_EQ(m.normals.size(), e.normals ? e.positions : 0);
      EXPECT_EQ(m.colors.size(), e.colors ? e.positions : 0);
      EXPECT_TRUE(m.uvs.empty());
      EXPECT_EQ(m.object_count, 1);
      for (const glm::vec3& p : m.positions)
        ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    }
  }
  EXPECT_EQ(found, expected.size());
}

TEST(PlyStlAssets, ScanAttributesAndBounds) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  Diagnostics diagnostics;
  const MeshFile frag =
      load_ply(facet::test::shared_path("assets/ply_scans/frag_115.ply"), Limits{}, diagnostics);
  // Unit normals (1 ± 2e-7 per SOURCE.md), colours decoded into 0..1, corners indexing both.
  for (const glm::vec3& n : frag.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-6f);
  for (const glm::vec3& c : frag.colors)
    ASSERT_TRUE(c.r >= 0 && c.r <= 1 && c.g >= 0 && c.g <= 1 && c.b >= 0 && c.b <= 1);
  for (const MeshCorner& c : frag.corners) {
    ASSERT_EQ(c.normal, c.position);
    ASSERT_EQ(c.uv, -1);
  }
  // The screwdriver (big-endian): about 0.029 x 0.030 x 0.089, longest along z.
  const MeshFile screwdriver =
      load_ply(facet::test::shared_path("assets/ply_scans/screwdriver.ply"), Limits{}, diagnostics);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : screwdriver.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  EXPECT_NEAR(hi.x - lo.x, 0.029f, 0.001f);
  EXPECT_NEAR(hi.y - lo.y, 0.030f, 0.001f);
  EXPECT_NEAR(hi.z - lo.z, 0.089f, 0.001f);
  // The ASCII STL's 3-digit exponents: 355.6 x 3.175 x 355.6 mm.
  const MeshFile tray = load_stl(facet::test::shared_path("assets/stl_models/1002_tray_bottom.STL"),
                                 Limits{}, diagnostics);
  lo = glm::vec3(1e30f);
  hi = glm::vec3(-1e30f);
  for (const glm::vec3& p : tray.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  EXPECT_NEAR(hi.x - lo.x, 355.6f, 0.05f);
  EXPECT_NEAR(hi.y - lo.y, 3.175f, 0.005f);
  EXPECT_NEAR(hi.z - lo.z, 355.6f, 0.05f);
  EXPECT_TRUE(diagnostics.warnings().empty());
}

// The PLY bunny and the OBJ bunny are the same surface: the same triangle count and bounds.
TEST(PlyStlAssets, PlyBunnyMatchesTheObjBunnysBounds) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  Diagnostics diagnostics;
  const MeshFile p = load_ply(facet::test::shared_path("assets/ply_stanford_bunny/bun_zipper.ply"),
                              Limits{}, diagnostics);
  const MeshFile o = load_obj(facet::test::shared_path("assets/stanford_bunny/stanford-bunny.obj"),
                              Limits{}, diagnostics);
  EXPECT_EQ(p.corners.size(), o.corners.size());
  // Bounds over the referenced vertices (the PLY has 1,113 strays).
  auto bounds = [](const MeshFile& m, glm::vec3& lo, glm::vec3& hi) {
    lo = glm::vec3(1e30f);
    hi = glm::vec3(-1e30f);
    for (const MeshCorner& c : m.corners) {
      lo = glm::min(lo, m.positions[size_t(c.position)]);
      hi = glm::max(hi, m.positions[size_t(c.position)]);
    }
  };
  glm::vec3 plo, phi, olo, ohi;
  bounds(p, plo, phi);
  bounds(o, olo, ohi);
  EXPECT_NEAR(glm::length(phi - plo), glm::length(ohi - olo), 1e-3f);
}

}  // namespace
}  // namespace facet
