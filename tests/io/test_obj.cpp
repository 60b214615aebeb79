// Tests of facet's own OBJ/MTL parser: the statement forms and their errors on small files written
// here, the limits (a 10^7-face file is refused before its triangles are allocated), and every OBJ
// under ../shared/assets, which must load with its documented triangle count or fail with an
// InputError.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "io/obj_loader.h"
#include "support/allocation_counter.h"
#include "support/cpu_time.h"
#include "support/test_support.h"

namespace facet {
namespace {

namespace fs = std::filesystem;

std::string write_file(const std::string& dir, const std::string& name,
                       const std::string& content) {
  const fs::path path = fs::path(dir) / name;
  fs::create_directories(path.parent_path());
  std::FILE* file = std::fopen(path.string().c_str(), "wb");
  EXPECT_NE(file, nullptr) << path;
  std::fwrite(content.data(), 1, content.size(), file);
  std::fclose(file);
  return path.string();
}

MeshFile load(const std::string& path, Diagnostics& diagnostics) {
  return load_obj(path, Limits{}, diagnostics);
}

MeshFile load_quiet(const std::string& path) {
  Diagnostics diagnostics;
  MeshFile model = load(path, diagnostics);
  EXPECT_TRUE(diagnostics.warnings().empty())
      << "first warning: " << diagnostics.warnings().front();
  return model;
}

// The InputError message of loading `content`, or "" when it loads.
std::string error_of(const std::string& test, const std::string& content, bool strict = false) {
  const std::string path = write_file(facet::test::scratch_dir(test), "m.obj", content);
  Diagnostics diagnostics(strict);
  try {
    load(path, diagnostics);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

size_t triangles(const MeshFile& m) {
  return m.corners.size() / 3;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

const char kSquare[] = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

TEST(ObjLoader, QuadAndPentagonAreFanTriangulated) {
  const std::string dir = facet::test::scratch_dir("obj_fan");
  const std::string path =
      write_file(dir, "m.obj", std::string(kSquare) + "v 0.5 2 0\nf 1 2 3 4\nf 1 2 3 5 4\n");
  const MeshFile m = load_quiet(path);
  ASSERT_EQ(triangles(m), 5u);
  ASSERT_EQ(m.triangle_material.size(), 5u);
  const int expected[5][3] = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 4}, {0, 4, 3}};
  for (int t = 0; t < 5; ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.corners[size_t(t * 3 + k)].position, expected[t][k]) << t << "," << k;
      EXPECT_EQ(m.corners[size_t(t * 3 + k)].uv, -1);
      EXPECT_EQ(m.corners[size_t(t * 3 + k)].normal, -1);
    }
    EXPECT_EQ(m.triangle_material[size_t(t)], -1);
  }
  EXPECT_EQ(m.positions.size(), 5u);
  EXPECT_EQ(m.positions[4], glm::vec3(0.5f, 2.0f, 0.0f));
  EXPECT_EQ(m.object_count, 1);  // faces without `o` still make one object
  EXPECT_EQ(m.group_count, 0);
}

TEST(ObjLoader, NegativeIndicesAreRelativeToTheVerticesSoFar) {
  const std::string dir = facet::test::scratch_dir("obj_negative");
  const std::string path = write_file(
      dir, "m.obj",
      std::string(kSquare) + "f -4 -3 -2 -1\nv 5 5 5\nvt 0 0\nvt 1 1\nf -5 -1/-1 -2/-2\n");
  const MeshFile m = load_quiet(path);
  ASSERT_EQ(triangles(m), 3u);
  EXPECT_EQ(m.corners[0].position, 0);
  EXPECT_EQ(m.corners[4].position, 2);
  EXPECT_EQ(m.corners[5].position, 3);
  EXPECT_EQ(m.corners[6].position, 0);
  EXPECT_EQ(m.corners[7].position, 4);
  EXPECT_EQ(m.corners[7].uv, 1);
  EXPECT_EQ(m.corners[8].position, 3);
  EXPECT_EQ(m.corners[8].uv, 0);
}

TEST(ObjLoader, AllCornerFormsAndMissingParts) {
  const std::string dir = facet::test::scratch_dir("obj_forms");
  const std::string path = write_file(dir, "m.obj",
                                      std::string(kSquare) +
                                          "vt 0.25 0.5 0.75\nvt 1\nvn 0 0 1\nvn 0 1 0\n"
                                          "f 1//2 2//1 3//2\n"
                                          "f 1/2 2/1 3/2\n"
                                          "f 1/1/2 2/2/1 3 \n");
  const MeshFile m = load_quiet(path);
  ASSERT_EQ(triangles(m), 3u);
  ASSERT_EQ(m.uvs.size(), 2u);
  EXPECT_EQ(m.uvs[0], glm::vec2(0.25f, 0.5f));  // the third vt component is ignored
  EXPECT_EQ(m.uvs[1], glm::vec2(1.0f, 0.0f));   // v defaults to 0
  EXPECT_EQ(m.corners[0].uv, -1);
  EXPECT_EQ(m.corners[0].normal, 1);
  EXPECT_EQ(m.corners[1].normal, 0);
  EXPECT_EQ(m.corners[3].uv, 1);
  EXPECT_EQ(m.corners[3].normal, -1);
  EXPECT_EQ(m.corners[6].uv, 0);
  EXPECT_EQ(m.corners[6].normal, 1);
  EXPECT_EQ(m.corners[8].uv, -1);  // plain `v` mixed into a v/vt/vn face
  EXPECT_EQ(m.corners[8].normal, -1);
}

TEST(ObjLoader, ForwardReferencesToLaterVerticesAreAllowed) {
  const std::string dir = facet::test::scratch_dir("obj_forward");
  const MeshFile m = load_quiet(write_file(dir, "m.obj", "f 1 2 3\n" + std::string(kSquare)));
  ASSERT_EQ(triangles(m), 1u);
  EXPECT_EQ(m.corners[2].position, 2);
}

TEST(ObjLoader, ObjectsGroupsAndMaterials) {
  const std::string dir = facet::test::scratch_dir("obj_materials");
  write_file(dir, "a.mtl",
             "# comment\nnewmtl red\nKd 1 0 0\nKs 0.5 0.5 0.5\nKe 0 0 2\nNs 64\nd 0.25\n"
             "Ka 1 1 1\nillum 2\nNi 1.5\n"
             "newmtl grey\nKd 0.5\nTr 0.75\n"
             "newmtl defaults\n");
  const std::string path =
      write_file(dir, "m.obj",
                 std::string(kSquare) +
                     "usemtl grey\n"  // before mtllib: names are resolved at the end
                     "mtllib a.mtl\n"
                     "o first\ng a b\nf 1 2 3\nusemtl red\nf 1 3 4\n"
                     "o second\ng c\ng d\nusemtl defaults\nf 1 2 4 3\nusemtl grey\nf 4 3 2\n");
  const MeshFile m = load_quiet(path);
  EXPECT_EQ(m.object_count, 2);
  EXPECT_EQ(m.group_count, 3);
  ASSERT_EQ(m.materials.size(), 3u);
  ASSERT_EQ(m.triangle_material.size(), 5u);
  EXPECT_EQ(m.triangle_material, (std::vector<int>{1, 0, 2, 2, 1}));
  const ObjMaterial& red = m.materials[0];
  EXPECT_EQ(red.name, "red");
  EXPECT_EQ(red.kd, glm::vec3(1, 0, 0));
  EXPECT_EQ(red.ks, glm::vec3(0.5f));
  EXPECT_EQ(red.ke, glm::vec3(0, 0, 2));
  EXPECT_EQ(red.ns, 64.0f);
  EXPECT_EQ(red.d, 0.25f);
  const ObjMaterial& grey = m.materials[1];
  EXPECT_EQ(grey.kd, glm::vec3(0.5f));           // one value = grey
  EXPECT_EQ(grey.d, 0.25f);                      // d = 1 - Tr
  const ObjMaterial& defaults = m.materials[2];  // SPEC §3 defaults
  EXPECT_EQ(defaults.kd, glm::vec3(0.8f));
  EXPECT_EQ(defaults.ks, glm::vec3(0.0f));
  EXPECT_EQ(defaults.ke, glm::vec3(0.0f));
  EXPECT_EQ(defaults.ns, 1.0f);
  EXPECT_EQ(defaults.d, 1.0f);
  EXPECT_EQ(defaults.map_kd, "");
  EXPECT_EQ(defaults.bump_multiplier, 1.0f);
}

TEST(ObjLoader, SeveralLibrariesAndNamesWithSpaces) {
  const std::string dir = facet::test::scratch_dir("obj_libraries");
  write_file(dir, "one.mtl", "newmtl shared\nKd 1 0 0\nnewmtl only one\nKd 0 1 0\n");
  write_file(dir, "two.mtl", "Ks 1 1 1\nnewmtl shared\nKd 0 0 1\n");
  write_file(dir, "sub dir/my lib.mtl", "newmtl spaced\nKs 0.5\n");
  const std::string path =
      write_file(dir, "m.obj",
                 "mtllib one.mtl two.mtl\nmtllib sub dir\\my lib.mtl\n" + std::string(kSquare) +
                     "usemtl shared\nf 1 2 3\nusemtl only one\nf 1 2 3\nusemtl spaced\nf 1 2 3\n");
  Diagnostics diagnostics;
  const MeshFile m = load(path, diagnostics);
  ASSERT_EQ(m.materials.size(), 3u);  // two.mtl's "shared" is read but not kept
  EXPECT_EQ(m.materials[1].name, "only one");
  EXPECT_EQ(m.materials[2].name, "spaced");
  EXPECT_EQ(m.triangle_material, (std::vector<int>{0, 1, 2}));  // the first "shared" wins
  EXPECT_EQ(m.materials[0].kd, glm::vec3(1, 0, 0));
  EXPECT_EQ(m.materials[1].ks, glm::vec3(0.0f));  // two.mtl's early Ks belongs to no material
  const auto& w = diagnostics.warnings();
  ASSERT_EQ(w.size(), 2u) << testing::PrintToString(w);
  // A library's warnings that may repeat come together after it is read, in their first order.
  EXPECT_TRUE(contains(w[0], "two.mtl:1: 'Ks' before any newmtl ignored")) << w[0];
  EXPECT_TRUE(contains(w[1], "two.mtl:2: material 'shared' defined again")) << w[1];
}

TEST(ObjLoader, TexturePathsAreResolvedAgainstTheMtlFolder) {
  const std::string dir = facet::test::scratch_dir("obj_textures");
  write_file(dir, "materials/lib.mtl",
             "newmtl wood\n"
             "map_Kd textures\\oak wood.png\n"
             "map_Ks -s 1 2 3 -clamp on ../shared/spec map.png  \n"
             "map_Ke -o 0.5 glow.png # a comment\n"
             "map_d -imfchan m alpha.png\n"
             "map_Bump -bm 0.5 normal map.png\n"
             "newmtl tail\n"
             "bump bump.png -bm 1.5\n"
             "newmtl norm\n"
             "norm -bm 2 n.png\n");
  const std::string path = write_file(dir, "m.obj", "mtllib materials/lib.mtl\n");
  const MeshFile m = load_quiet(path);
  ASSERT_EQ(m.materials.size(), 3u);
  const std::string folder = (fs::path(dir) / "materials").lexically_normal().generic_string();
  const ObjMaterial& wood = m.materials[0];
  EXPECT_EQ(wood.map_kd, folder + "/textures/oak wood.png");
  // As the MTL wrote it, beside the MTL: not folded as text (through a link, ".." is elsewhere).
  EXPECT_EQ(wood.map_ks, folder + "/../shared/spec map.png");
  EXPECT_EQ(wood.map_ke, folder + "/glow.png");
  EXPECT_EQ(wood.map_d, folder + "/alpha.png");
  EXPECT_EQ(wood.map_bump, folder + "/normal map.png");
  EXPECT_EQ(wood.bump_multiplier, 0.5f);
  EXPECT_EQ(m.materials[1].map_bump, folder + "/bump.png");  // option after the file name
  EXPECT_EQ(m.materials[1].bump_multiplier, 1.5f);
  EXPECT_EQ(m.materials[2].map_bump, folder + "/n.png");
  EXPECT_EQ(m.materials[2].bump_multiplier, 2.0f);
}

TEST(ObjLoader, LineEndingsTabsCommentsContinuationAndBom) {
  const std::string dir = facet::test::scratch_dir("obj_lines");
  const std::string path = write_file(dir, "m.obj",
                                      "\xEF\xBB\xBF# exported on Windows\r\n"
                                      "v\t0 0 0\r\n  v 1 0 0   # trailing comment\r\nv +1 1 0\t\r\n"
                                      "v 0 \\\r\n1 0\r\n"
                                      "\r\n   \t\r\n"
                                      "f 1 2 \\\n3 4\r\n"
                                      "f 1 2 3");  // no newline at the end
  const MeshFile m = load_quiet(path);
  ASSERT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.positions[2], glm::vec3(1, 1, 0));
  EXPECT_EQ(m.positions[3], glm::vec3(0, 1, 0));
  EXPECT_EQ(triangles(m), 3u);
}

TEST(ObjLoader, LineNumbersCountPhysicalLines) {
  // The face on line 7 follows a continued line: its number must still be the file's line.
  const std::string message =
      error_of("obj_line_numbers", std::string(kSquare) + "v 1 \\\n 2 3\nf 1 2 9\n");
  EXPECT_TRUE(contains(message, "m.obj:7: vertex index 9 out of range (5 vertices)")) << message;
}

TEST(ObjLoader, VertexIndexOutOfRangeIsAnErrorWithItsLine) {
  const std::string message = error_of("obj_range", std::string(kSquare) +
                                                        "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                                        "f 1 2 3\n\nf 1 2 12\n");
  EXPECT_TRUE(contains(message, ":11:")) << message;
  EXPECT_TRUE(contains(message, "vertex index 12 out of range (8 vertices)")) << message;
  const std::string negative = error_of("obj_range_negative", std::string(kSquare) + "f -5 1 2\n");
  EXPECT_TRUE(contains(negative, ":5: vertex index -5 out of range (4 vertices)")) << negative;
}

TEST(ObjLoader, IndexZeroIsAnError) {
  const std::string message = error_of("obj_zero", std::string(kSquare) + "f 0 1 2\n");
  EXPECT_TRUE(contains(message, "m.obj:5: vertex index 0")) << message;
}

TEST(ObjLoader, BadNumbersAreErrorsWithTheirLine) {
  for (const char* bad :
       {"nan", "NaN", "inf", "-infinity", "abc", "1.0.0", "1e999", "0x10", "1,5"}) {
    const std::string message =
        error_of("obj_numbers", std::string("v 0 0 0\nv 1 0 0\nv 0 ") + bad + " 0\n");
    EXPECT_TRUE(contains(message, "m.obj:3: '")) << bad << ": " << message;
  }
  EXPECT_EQ(error_of("obj_numbers_ok", "v 1e-50 -.5 +2.\nv 1E3 0 0 1\nv 1 2 3 0.5 0.5 0.5\n"), "");
  EXPECT_TRUE(contains(error_of("obj_v_count", "v 1 2\n"), "m.obj:1: v takes 3, 4 or 6 numbers"));
  EXPECT_TRUE(contains(error_of("obj_vn_count", "vn 1 2\n"), "m.obj:1: vn takes 3 numbers"));
  EXPECT_TRUE(contains(error_of("obj_vt_count", "vt\n"), "m.obj:1: vt takes 1 to 3 numbers"));
}

TEST(ObjLoader, MalformedFacesAreErrors) {
  const std::string base = std::string(kSquare) + "vt 0 0\nvn 0 0 1\n";
  EXPECT_TRUE(
      contains(error_of("obj_face2", base + "f 1 2\n"), "m.obj:7: a face needs at least 3"));
  EXPECT_TRUE(contains(error_of("obj_face0", base + "f\n"), "m.obj:7: a face needs at least 3"));
  for (const char* bad : {"1/1/1/1", "1/", "a", "1//", "/1", "1/x", "1.5"}) {
    const std::string message = error_of("obj_face_bad", base + "f 1 2 " + bad + "\n");
    EXPECT_TRUE(contains(message, "m.obj:7: malformed face corner")) << bad << ": " << message;
  }
}

TEST(ObjLoader, UvOrNormalIndexOutOfRangeIsAWarningAndDropped) {
  const std::string dir = facet::test::scratch_dir("obj_uv_range");
  const std::string path =
      write_file(dir, "m.obj", std::string(kSquare) + "vt 0 0\nf 1/1 2/5 3/0\nf 1//1 2//2 3//-1\n");
  {
    Diagnostics diagnostics;
    const MeshFile m = load(path, diagnostics);
    ASSERT_EQ(triangles(m), 2u);
    EXPECT_EQ(m.corners[0].uv, 0);
    EXPECT_EQ(m.corners[1].uv, -1);
    EXPECT_EQ(m.corners[2].uv, -1);
    EXPECT_EQ(m.corners[3].normal, -1);
    ASSERT_EQ(diagnostics.warnings().size(), 2u);  // one per kind, with the count
    EXPECT_TRUE(contains(diagnostics.warnings()[0], "m.obj:6: uv index 5 out of range (1 uvs)"))
        << diagnostics.warnings()[0];
    EXPECT_TRUE(contains(diagnostics.warnings()[0], "2 times")) << diagnostics.warnings()[0];
    EXPECT_TRUE(contains(diagnostics.warnings()[1], "m.obj:7: normal index 1 out of range"))
        << diagnostics.warnings()[1];
  }
  Diagnostics strict(true);
  try {
    load(path, strict);
    FAIL() << "strict mode must turn the warning into an error";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "m.obj:6: uv index 5 out of range")) << e.what();
  }
}

TEST(ObjLoader, MissingMtlUnknownMaterialAndIgnoredStatementsWarn) {
  const std::string dir = facet::test::scratch_dir("obj_warnings");
  const std::string path =
      write_file(dir, "m.obj",
                 "mtllib missing file.mtl\n" + std::string(kSquare) +
                     "usemtl nowhere\nf 1 2 3\nl 1 2\nl 2 3\np 1\ncstype bezier\n"
                     "cstype rat bezier\nvp 0 0\ns off\nf 1 3 4\n");
  Diagnostics diagnostics;
  const MeshFile m = load(path, diagnostics);
  EXPECT_EQ(triangles(m), 2u);
  EXPECT_EQ(m.triangle_material, (std::vector<int>{-1, -1}));
  const auto& w = diagnostics.warnings();
  auto has = [&](const std::string& text) {
    for (const std::string& s : w) {
      if (contains(s, text)) return true;
    }
    return false;
  };
  EXPECT_EQ(w.size(), 6u);
  EXPECT_TRUE(has("m.obj:1: material library")) << testing::PrintToString(w);
  EXPECT_TRUE(has("missing file.mtl' not found")) << testing::PrintToString(w);
  EXPECT_TRUE(has("m.obj:6: unknown material 'nowhere'")) << testing::PrintToString(w);
  EXPECT_TRUE(has("m.obj:8: 'l' elements ignored (lines) (2 times")) << testing::PrintToString(w);
  EXPECT_TRUE(has("m.obj:10: 'p' elements ignored")) << testing::PrintToString(w);
  EXPECT_TRUE(has("m.obj:11: unknown OBJ statement 'cstype' ignored (2 times"))
      << testing::PrintToString(w);
  EXPECT_TRUE(has("m.obj:13: unknown OBJ statement 'vp'")) << testing::PrintToString(w);

  const std::string strict = error_of("obj_warnings_strict", "mtllib gone.mtl\n", true);
  EXPECT_TRUE(contains(strict, "m.obj:1: material library")) << strict;
}

// Issue 21: a finite number too large for a float is named as that, not as "not a number".
TEST(ObjLoader, NumberBeyondFloatRangeSaysSo) {
  const std::string dir = facet::test::scratch_dir("obj_float_range");
  const std::string path = write_file(dir, "m.obj", "v 0 0 0\nv 1e308 0 0\n");
  Diagnostics diagnostics;
  try {
    load(path, diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "m.obj:2: '1e308' is beyond the range of a float")) << e.what();
  }
}

TEST(ObjLoader, MtlErrorsNameTheMtlFileAndLine) {
  const std::string dir = facet::test::scratch_dir("obj_mtl_error");
  write_file(dir, "bad.mtl", "newmtl a\nKd 1 1 1\nNs nan\n");
  const std::string path = write_file(dir, "m.obj", "mtllib bad.mtl\n");
  Diagnostics diagnostics;
  try {
    load(path, diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "bad.mtl:3: 'nan' is not a finite number")) << e.what();
  }
  write_file(dir, "warn.mtl", "Kd 1 1 1\nnewmtl a\nPr 0.5\nKd 1 0\nmap_Kd\n");
  write_file(dir, "w.obj", "mtllib warn.mtl\n");
  try {
    load(path.substr(0, path.size() - 5) + "w.obj", diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "warn.mtl:4: a colour takes 1 or 3 numbers")) << e.what();
  }
}

TEST(ObjLoader, MtlWarnings) {
  const std::string dir = facet::test::scratch_dir("obj_mtl_warnings");
  write_file(dir, "warn.mtl", "Kd 1 1 1\nnewmtl a\nPr 0.5\nmap_Kd\nmap_Kd -zz 1 t.png\n");
  Diagnostics diagnostics;
  const MeshFile m = load(write_file(dir, "m.obj", "mtllib warn.mtl\n"), diagnostics);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].kd, glm::vec3(0.8f));
  const std::string folder = fs::path(dir).lexically_normal().generic_string();
  EXPECT_EQ(m.materials[0].map_kd, folder + "/1 t.png");  // an unknown option takes no argument
  const auto& w = diagnostics.warnings();
  ASSERT_EQ(w.size(), 4u) << testing::PrintToString(w);
  EXPECT_TRUE(contains(w[0], "warn.mtl:4: texture statement without a file name")) << w[0];
  EXPECT_TRUE(contains(w[1], "warn.mtl:1: 'Kd' before any newmtl")) << w[1];
  EXPECT_TRUE(contains(w[2], "warn.mtl:3: unknown MTL statement 'Pr'")) << w[2];
  EXPECT_TRUE(contains(w[3], "warn.mtl:5: unknown texture option '-zz'")) << w[3];
}

TEST(ObjLoader, MissingFileAndSizeLimit) {
  const std::string dir = facet::test::scratch_dir("obj_missing");
  Diagnostics diagnostics;
  try {
    load((fs::path(dir) / "nothing.obj").string(), diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "nothing.obj: cannot open (")) << e.what();
  }
  EXPECT_THROW(load(dir, diagnostics), InputError);  // a folder
  const std::string path = write_file(dir, "m.obj", kSquare);
  Limits small;
  small.max_file_bytes = 10;
  try {
    load_obj(path, small, diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "over the limit of 10 bytes")) << e.what();
  }
}

TEST(ObjLoader, TriangleLimitCountsTriangulatedFaces) {
  const std::string dir = facet::test::scratch_dir("obj_triangle_limit");
  const std::string path = write_file(dir, "m.obj", std::string(kSquare) + "f 1 2 3 4\nf 1 2 3\n");
  Limits limits;
  limits.max_triangles = 3;
  Diagnostics diagnostics;
  EXPECT_EQ(triangles(load_obj(path, limits, diagnostics)), 3u);
  limits.max_triangles = 2;
  try {
    load_obj(path, limits, diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "m.obj:6: more than 2 triangles")) << e.what();
  }
}

// A limit check, bounded by work rather than time: 10^7 faces (~80 MB) must be refused by the
// pre-scan at the first face over the limit, before anything per triangle is allocated. All
// that the refusal may allocate is the file's own bytes (read whole) and 1 MiB besides; the
// parse's vectors would take 12 bytes of corners and more per triangle, ~100 MB reserved for 8M.
TEST(ObjLoader, TenMillionFacesAreRefusedBeforeAnyTriangleIsAllocated) {
  const std::string dir = facet::test::scratch_dir("obj_ten_million");
  std::string content = "v 0 0 0\n";
  const std::string face = "f 1 1 1\n";
  content.reserve(content.size() + face.size() * 10'000'000);
  for (int i = 0; i < 10'000'000; ++i) content += face;
  const std::string path = write_file(dir, "big.obj", content);
  const uint64_t file_bytes = content.size();
  content.clear();
  content.shrink_to_fit();
  Diagnostics diagnostics;
  facet::test::Counting counting;
  try {
    load(path, diagnostics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "big.obj:8000002: more than 8000000 triangles")) << e.what();
  }
  const facet::test::AllocationCount allocated = counting.count();
  std::cout << "  refused after allocating " << allocated.bytes << " bytes for a " << file_bytes
            << "-byte file\n";
  EXPECT_LT(allocated.bytes, file_bytes + (1u << 20));
  fs::remove(path);
}

// ---------------------------------------------------------------------------------------------
// The shared assets

struct AssetOutcome {
  std::optional<size_t> triangles;  // empty = InputError
  std::string error;
  std::vector<std::string> warnings;
  MeshFile model;
};

AssetOutcome load_asset(const std::string& relative) {
  AssetOutcome outcome;
  Diagnostics diagnostics;
  try {
    outcome.model = load(facet::test::shared_path("assets/" + relative), diagnostics);
    outcome.triangles = triangles(outcome.model);
  } catch (const InputError& e) {
    outcome.error = e.what();
  }
  outcome.warnings = diagnostics.warnings();
  return outcome;
}

TEST(ObjAssets, EveryObjLoadsOrFailsCleanly) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  // Triangle counts from each asset's SOURCE.md; nullopt where the file is meant to be rejected.
  const std::map<std::string, std::optional<size_t>> expected = {
      {"tinyrenderer_african_head/african_head.obj", 2492},
      {"tinyrenderer_african_head/african_head_eye_inner.obj", 760},
      {"tinyrenderer_african_head/african_head_eye_outer.obj", 760},
      {"tinyrenderer_diablo3_pose/diablo3_pose.obj", 5022},
      {"tinyrenderer_floor_grid/floor.obj", 2},
      {"stanford_bunny/stanford-bunny.obj", 69451},
      {"stanford_dragon_100k/dragon.obj", 100000},
      {"utah_teapot/teapot.obj", 6320},
      {"suzanne_obj/suzanne.obj", 968},
      {"spot/spot_control_mesh.obj", 372},
      {"spot/spot_quadrangulated.obj", 5856},
      {"spot/spot_triangulated.obj", 5856},
      {"obj_tricky_tinyobjloader/catmark_torus_creases0.obj", 64},
      {"obj_tricky_tinyobjloader/cornell_box.obj", 36},
      {"obj_tricky_tinyobjloader/cube-vertex-w-component.obj", 12},
      {"obj_tricky_tinyobjloader/invalid-relative-vertex-index.obj", std::nullopt},
      {"obj_tricky_tinyobjloader/issue-140-zero-face-idx.obj", std::nullopt},
      {"obj_tricky_tinyobjloader/issue-161-inconsistent-f.obj", 12},
      {"obj_tricky_tinyobjloader/line-prim.obj", 0},
      {"obj_tricky_tinyobjloader/points-prim.obj", 0},
      {"obj_tricky_tinyobjloader/mtl filename with whitespace issue46.obj", 12},
      {"obj_tricky_tinyobjloader/smoothing-group-two-squares.obj", 3},
      {"obj_tricky_tinyobjloader/texture-filename-with-whitespace.obj", 12},
      {"obj_tricky_tinyobjloader/texture-options-issue-85.obj", 1},
  };
  const fs::path root = facet::test::shared_path("assets");
  size_t found = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".obj") continue;
    const std::string relative = entry.path().lexically_relative(root).generic_string();
    const AssetOutcome outcome = load_asset(relative);  // any other exception fails the test
    std::cout << "  " << relative << " -> "
              << (outcome.triangles ? std::to_string(*outcome.triangles) + " triangles"
                                    : "error: " + outcome.error)
              << ", " << outcome.warnings.size() << " warning(s)\n";
    for (const std::string& w : outcome.warnings) std::cout << "      warning: " << w << "\n";
    const auto it = expected.find(relative);
    if (it == expected.end()) continue;  // a new asset: loading or a clean error is enough
    ++found;
    EXPECT_EQ(outcome.triangles, it->second) << relative << ": " << outcome.error;
    if (outcome.triangles) {
      EXPECT_EQ(outcome.model.triangle_material.size(), *outcome.triangles);
    }
  }
  EXPECT_EQ(found, expected.size());
}

TEST(ObjAssets, TrickyFilesQuirks) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const std::string dir = facet::test::shared_path("assets/obj_tricky_tinyobjloader");
  const std::string folder = fs::path(dir).lexically_normal().generic_string();
  {
    // Three mtllib names with `\ `-escaped spaces; the first two do not exist.
    const AssetOutcome o =
        load_asset("obj_tricky_tinyobjloader/mtl filename with whitespace issue46.obj");
    ASSERT_EQ(o.model.materials.size(), 1u);
    EXPECT_EQ(o.model.materials[0].name, "green");
    EXPECT_EQ(o.model.materials[0].kd, glm::vec3(0, 1, 0));
    EXPECT_EQ(o.model.triangle_material, std::vector<int>(12, 0));
    EXPECT_EQ(o.model.group_count, 6);
    ASSERT_EQ(o.warnings.size(), 2u);
    EXPECT_TRUE(contains(o.warnings[0], "invalid-file-without-spaces.mtl' not found"));
    EXPECT_TRUE(contains(o.warnings[1], "invalid file with spaces.mtl' not found"));
  }
  {
    const AssetOutcome o =
        load_asset("obj_tricky_tinyobjloader/texture-filename-with-whitespace.obj");
    EXPECT_TRUE(o.warnings.empty()) << testing::PrintToString(o.warnings);
    ASSERT_EQ(o.model.materials.size(), 5u);
    EXPECT_EQ(o.model.materials[0].map_kd, folder + "/texture 01.png");  // absent: just a path
    EXPECT_EQ(o.model.materials[1].map_bump, folder + "/bump 01.png");
    EXPECT_EQ(o.model.materials[1].bump_multiplier, 2.0f);
    // "g back cube" has no usemtl of its own and keeps "white".
    EXPECT_EQ(o.model.triangle_material, (std::vector<int>{0, 0, 0, 0, 1, 1, 0, 0, 2, 2, 0, 0}));
  }
  {
    const AssetOutcome o = load_asset("obj_tricky_tinyobjloader/texture-options-issue-85.obj");
    EXPECT_TRUE(o.warnings.empty()) << testing::PrintToString(o.warnings);
    ASSERT_EQ(o.model.materials.size(), 3u);
    const ObjMaterial& a = o.model.materials[0];
    EXPECT_EQ(a.map_kd, folder + "/diffuse.jpg");
    EXPECT_EQ(a.map_ks, folder + "/specular.jpg");
    EXPECT_EQ(a.map_bump, folder + "/bumpmap.jpg");
    EXPECT_EQ(a.bump_multiplier, 3.0f);
    EXPECT_EQ(a.kd, glm::vec3(0.0f));
    const ObjMaterial& b = o.model.materials[1];
    EXPECT_EQ(b.map_kd, folder + "/diffuse.jpg");
    EXPECT_EQ(b.map_ks, folder + "/specular.jpg");
    EXPECT_EQ(b.map_bump, folder + "/bumpmap2.jpg");
    EXPECT_EQ(b.bump_multiplier, 1.5f);
    const ObjMaterial& c = o.model.materials[2];
    EXPECT_EQ(c.map_d, folder + "/alpha.jpg");
    EXPECT_EQ(c.map_bump, folder + "/bump.jpg");
    EXPECT_EQ(o.model.triangle_material, std::vector<int>{0});
    EXPECT_EQ(o.model.object_count, 1);
  }
  {
    const AssetOutcome o = load_asset("obj_tricky_tinyobjloader/cornell_box.obj");
    EXPECT_TRUE(o.warnings.empty()) << testing::PrintToString(o.warnings);
    EXPECT_EQ(o.model.object_count, 9);
    EXPECT_EQ(o.model.materials.size(), 5u);
    EXPECT_EQ(o.model.positions.size(), 76u);
  }
  {
    const AssetOutcome o = load_asset("obj_tricky_tinyobjloader/cube-vertex-w-component.obj");
    EXPECT_TRUE(o.warnings.empty()) << testing::PrintToString(o.warnings);
    ASSERT_EQ(o.model.positions.size(), 8u);
    EXPECT_EQ(o.model.positions[0], glm::vec3(0, 2, 2));  // w ignored
  }
  {
    const AssetOutcome o = load_asset("obj_tricky_tinyobjloader/invalid-relative-vertex-index.obj");
    EXPECT_TRUE(
        contains(o.error, "invalid-relative-vertex-index.obj:1: vertex index -4 out of range"))
        << o.error;
    const AssetOutcome z = load_asset("obj_tricky_tinyobjloader/issue-140-zero-face-idx.obj");
    EXPECT_TRUE(contains(z.error, "issue-140-zero-face-idx.obj:16: vertex index 0")) << z.error;
  }
  {
    // Dangling normal indices (the vn lines are commented out): dropped with one warning.
    const AssetOutcome o = load_asset("obj_tricky_tinyobjloader/smoothing-group-two-squares.obj");
    ASSERT_EQ(o.warnings.size(), 1u) << testing::PrintToString(o.warnings);
    EXPECT_TRUE(contains(o.warnings[0], ":21: normal index 1 out of range (0 normals)"))
        << o.warnings[0];
    for (const MeshCorner& c : o.model.corners) EXPECT_EQ(c.normal, -1);
  }
  {
    const AssetOutcome o = load_asset("obj_tricky_tinyobjloader/catmark_torus_creases0.obj");
    EXPECT_EQ(o.warnings.size(), 2u) << testing::PrintToString(o.warnings);  // vn indices, `t`
    for (const MeshCorner& c : o.model.corners) {
      EXPECT_EQ(c.normal, -1);
      EXPECT_GE(c.uv, 0);
    }
  }
  {
    const AssetOutcome o = load_asset("obj_tricky_tinyobjloader/issue-161-inconsistent-f.obj");
    ASSERT_EQ(o.warnings.size(), 1u) << testing::PrintToString(o.warnings);
    EXPECT_TRUE(contains(o.warnings[0], "unknown material 'cube'")) << o.warnings[0];
    EXPECT_EQ(o.model.corners[32].uv, 2);
    EXPECT_EQ(o.model.corners[33].uv, -1);  // the last face switches to plain `v`
  }
  for (const char* name : {"line-prim.obj", "points-prim.obj"}) {
    const AssetOutcome o = load_asset(std::string("obj_tricky_tinyobjloader/") + name);
    ASSERT_EQ(o.warnings.size(), 1u) << name;
    EXPECT_TRUE(contains(o.warnings[0], "elements ignored")) << o.warnings[0];
    EXPECT_EQ(o.model.positions.size(), 8u);
  }
}

TEST(ObjAssets, LargeModelsKeepTheirData) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const AssetOutcome dragon = load_asset("stanford_dragon_100k/dragon.obj");
  ASSERT_EQ(dragon.triangles, 100000u) << dragon.error;
  EXPECT_EQ(dragon.model.positions.size(), 50000u);
  ASSERT_EQ(dragon.warnings.size(), 1u);  // dragon.mtl is absent upstream too
  EXPECT_TRUE(contains(dragon.warnings[0], "dragon.obj:4: material library")) << dragon.warnings[0];

  const AssetOutcome diablo = load_asset("tinyrenderer_diablo3_pose/diablo3_pose.obj");
  ASSERT_EQ(diablo.triangles, 5022u) << diablo.error;
  EXPECT_TRUE(diablo.warnings.empty()) << testing::PrintToString(diablo.warnings);
  EXPECT_EQ(diablo.model.uvs.size(), 3263u);
  EXPECT_EQ(diablo.model.normals.size(), 2519u);
  EXPECT_EQ(diablo.model.group_count, 2);
  for (const MeshCorner& c : diablo.model.corners) {
    EXPECT_GE(c.uv, 0);
    EXPECT_GE(c.normal, 0);
  }

  const AssetOutcome suzanne = load_asset("suzanne_obj/suzanne.obj");
  ASSERT_EQ(suzanne.triangles, 968u);
  EXPECT_EQ(suzanne.model.normals.size(), 507u);
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// n distinct material names, each used by one face (issue 21: the name lookups were scans).
std::string obj_of_usemtl_names(size_t n) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (size_t i = 0; i < n; ++i) text += "usemtl m" + std::to_string(i) + "\nf 1 2 3\n";
  return text;
}

// Linear, not quadratic: 100k names took minutes when each was compared with all before it.
TEST(LoaderScaling, HundredThousandUsemtlNamesLoadInUnderTwoSeconds) {
  const std::string path = test::scratch_dir("usemtl_scaling") + "/m.obj";
  const std::string text = obj_of_usemtl_names(100000);
  Diagnostics diagnostics(false);
  MeshFile model;
  const double seconds = test::cpu_seconds([&] {
    Diagnostics each(false);
    model = parse_obj(text, path, Limits{}, each);
    diagnostics = each;
  });
  ASSERT_EQ(model.triangle_material.size(), 100000u);
  // Each name is unknown: the first Diagnostics::kMaxKept warnings, then one that counts the rest.
  ASSERT_EQ(diagnostics.warnings().size(), Diagnostics::kMaxKept + 1);
  EXPECT_TRUE(contains(diagnostics.warnings()[0], "m.obj:4: unknown material 'm0'"))
      << diagnostics.warnings()[0];
  EXPECT_EQ(diagnostics.warnings().back(),
            path + ": 99000 more warnings not shown (the first 1000 are)");
  test::expect_under_two_seconds(seconds, "100k usemtl names");
}

TEST(LoaderScaling, NewmtlRedefinitionsWarnOnceWithTheirCount) {
  auto mtl = [](size_t n) {
    std::string text;
    for (size_t i = 0; i < n; ++i) text += "newmtl m" + std::to_string(i) + "\nKd 1 0 0\n";
    return text;
  };
  const std::string path = test::scratch_dir("newmtl_scaling") + "/m.mtl";
  const std::string text = mtl(100000) + mtl(100000);
  Diagnostics diagnostics(false);
  std::vector<ObjMaterial> materials;
  MaterialNames names;
  const double seconds = test::cpu_seconds([&] {
    Diagnostics each(false);
    materials.clear();
    names.clear();
    parse_mtl(text, path, each, materials, names);
    diagnostics = each;
  });
  // Every name defined twice: one warning with the count, not one per name.
  ASSERT_EQ(diagnostics.warnings().size(), 1u);
  EXPECT_TRUE(contains(diagnostics.warnings()[0],
                       "m.mtl:200001: material 'm0' defined again; the first one is used "
                       "(100000 times in this file)"))
      << diagnostics.warnings()[0];
  EXPECT_EQ(names.at("m99999"), 99999u);  // the first definition
  EXPECT_EQ(materials.size(), 100000u);   // the second is not kept
  test::expect_under_two_seconds(seconds, "200k newmtl lines");
}

// 200k mtllib lines naming one library read it once: a second reading would define its
// material again, which would warn.
TEST(LoaderScaling, EachMaterialLibraryIsReadOnce) {
  const std::string dir = test::scratch_dir("mtllib_once");
  std::ofstream(dir + "/a.mtl") << "newmtl red\nKd 1 0 0\n";
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int i = 0; i < 200000; ++i) text += "mtllib a.mtl\n";
  text += "usemtl red\nf 1 2 3\n";
  Diagnostics diagnostics(false);
  MeshFile model;
  const double seconds = test::cpu_seconds([&] {
    Diagnostics each(false);
    model = parse_obj(text, dir + "/m.obj", Limits{}, each);
    diagnostics = each;
  });
  EXPECT_TRUE(diagnostics.warnings().empty()) << diagnostics.warnings()[0];
  ASSERT_EQ(model.materials.size(), 1u);
  EXPECT_EQ(model.triangle_material[0], 0);
  test::expect_under_two_seconds(seconds, "200k mtllib lines");
}

// Distinct materials are bounded (Limits::max_materials) across all of a model's libraries,
// where each costs memory; the same name again costs none and is not counted.
TEST(ObjLoader, MaterialsOverTheLimitAreAnError) {
  const std::string dir = test::scratch_dir("material_limit");
  std::ofstream(dir + "/a.mtl") << "newmtl a\nnewmtl b\nnewmtl a\nnewmtl a\n";
  std::ofstream(dir + "/b.mtl") << "newmtl c\nnewmtl d\n";
  const std::string text = "mtllib a.mtl\nmtllib b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  Limits limits;
  limits.max_materials = 4;
  Diagnostics diagnostics(false);
  EXPECT_EQ(parse_obj(text, dir + "/m.obj", limits, diagnostics).materials.size(), 4u);
  limits.max_materials = 3;
  try {
    parse_obj(text, dir + "/m.obj", limits, diagnostics);
    FAIL() << "a fourth material was accepted under a limit of 3";
  } catch (const LimitError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + "/b.mtl:2: more than 3 materials, over the material limit");
  }
}

}  // namespace
}  // namespace facet
