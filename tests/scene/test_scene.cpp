// The scene layer: the JSON reader's line numbers, SPEC §3's defaults and errors, material
// overrides on meshes, the generated primitives, mip chains, and the framing of bare models.
#include <gtest/gtest.h>

#include <fstream>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/json_reader.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"
#include "support/cpu_time.h"
#include "support/test_support.h"

namespace facet {
namespace {

std::string write_scene(const std::string& test, const std::string& json) {
  std::string path = test::scratch_dir(test) + "/scene.json";
  std::ofstream(path) << json;
  return path;
}

std::string load_error(const std::string& test, const std::string& json) {
  try {
    load_scene_file(write_scene(test, json), LoadOptions{});
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(JsonReader, RemembersLinesOfKeysAndValues) {
  JsonNode root = parse_json("{\n  \"a\": 1,\n  \"b\": [\n    2,\n    3\n  ]\n}\n", "x.json");
  ASSERT_EQ(root.members.size(), 2u);
  EXPECT_EQ(root.members[0].second.line, 2);
  EXPECT_EQ(root.members[1].second.line, 3);
  EXPECT_EQ(root.members[1].second.items[0].line, 4);  // a number ending its line
  EXPECT_EQ(root.members[1].second.items[1].line, 5);
}

TEST(JsonReader, SyntaxErrorsNameTheLine) {
  try {
    parse_json("{\n\"a\": 1,\n\"b\": ]\n}", "bad.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("bad.json:3: invalid JSON", 0), 0u) << error.what();
  }
}

TEST(JsonReader, RefusesDeepNestingAndDuplicateKeys) {
  std::string deep(100000, '[');
  EXPECT_THROW(parse_json(deep, "deep.json"), InputError);
  EXPECT_THROW(parse_json("{\"a\": 1, \"a\": 2}", "dup.json"), InputError);
}

TEST(SceneFile, EmptySceneHasSpecDefaults) {
  auto scene = load_scene_file(write_scene("defaults", "{}"), LoadOptions{});
  EXPECT_EQ(scene->camera.position, (Vec3{0, 0, 5}));
  EXPECT_EQ(scene->camera.look_at, (Vec3{0, 0, 0}));
  EXPECT_EQ(scene->camera.fov_y_degrees, 60.0f);
  EXPECT_FLOAT_EQ(scene->camera.near_plane, 0.1f);
  EXPECT_EQ(scene->camera.far_plane, 100.0f);
  EXPECT_EQ(scene->options.width, 1280);
  EXPECT_EQ(scene->options.height, 720);
  EXPECT_EQ(scene->options.msaa, 1);
  EXPECT_EQ(scene->options.ssaa, 1);
  EXPECT_EQ(scene->options.filter, TextureFilter::kTrilinear);
  EXPECT_EQ(scene->options.anisotropy, 16);
  EXPECT_EQ(scene->options.shadows, ShadowMode::kOff);
  EXPECT_EQ(scene->options.shadow_map_size, 1024);
  EXPECT_EQ(scene->options.cull, CullMode::kBack);
  EXPECT_EQ(scene->options.exposure, 1.0f);
  EXPECT_EQ(scene->ambient, glm::vec3(0.0f));
  EXPECT_TRUE(scene->lights.empty());
  EXPECT_TRUE(scene->objects.empty());
}

TEST(SceneFile, ErrorsNameFileAndLine) {
  std::string error = load_error("unknown_key", "{\n  \"camera\": {},\n  \"lihgts\": []\n}\n");
  EXPECT_NE(error.find("scene.json:3: unknown key \"lihgts\""), std::string::npos) << error;
  error = load_error("wrong_type", "{\n  \"camera\": {\n    \"fov_y\": \"wide\"\n  }\n}\n");
  EXPECT_NE(error.find("scene.json:3: \"fov_y\" must be a number"), std::string::npos) << error;
  error = load_error("bad_msaa", "{\"render\": {\"msaa\": 3}}");
  EXPECT_NE(error.find("scene.json:1: \"msaa\" must be 1, 2, 4 or 8"), std::string::npos) << error;
  error = load_error("both", "{\"objects\": [{\"primitive\": \"cube\", \"mesh\": \"a.obj\"}]}");
  EXPECT_NE(error.find("exactly one of"), std::string::npos) << error;
  error = load_error("zero_width", "{\"image\": {\"width\": 0}}");
  EXPECT_NE(error.find("scene.json:1: \"width\" must be an integer in 1..16384"), std::string::npos)
      << error;
  error = load_error("missing_mesh", "{\"objects\": [{\"mesh\": \"nowhere.obj\"}]}");
  EXPECT_NE(error.find("nowhere.obj: cannot open"), std::string::npos) << error;
}

TEST(SceneFile, ReadsLightsAndTransforms) {
  auto scene = load_scene_file(write_scene("lights", R"({
    "lights": [
      {"type": "spot", "position": [0, 3, 0], "direction": [0, -2, 0], "power": 800,
       "inner_angle": 20, "outer_angle": 30},
      {"type": "directional", "direction": [-1, -2, -1], "irradiance": 2.0}],
    "objects": [{"primitive": "cube", "translate": [1, 2, 3], "rotate": [90, 0, 0], "scale": [2, 1, 1]}]
  })"),
                               LoadOptions{});
  ASSERT_EQ(scene->lights.size(), 2u);
  EXPECT_EQ(scene->lights[0].direction, glm::vec3(0, -1, 0));
  EXPECT_NEAR(scene->lights[0].cos_inner, std::cos(glm::radians(20.0f)), 1e-6);
  EXPECT_NEAR(scene->lights[1].direction.y, -2.0f / std::sqrt(6.0f), 1e-6);
  // M = T · Rz · Ry · Rx · S: (1, 0, 0) scales to (2, 0, 0); (0, 1, 0) rotates about X to (0, 0,
  // 1).
  const glm::mat4& m = scene->objects[0].model;
  glm::vec3 x = glm::vec3(m * glm::vec4(1, 0, 0, 1)), y = glm::vec3(m * glm::vec4(0, 1, 0, 1));
  EXPECT_NEAR(glm::distance(x, glm::vec3(3, 2, 3)), 0.0f, 1e-5);
  EXPECT_NEAR(glm::distance(y, glm::vec3(1, 2, 4)), 0.0f, 1e-5);
}

TEST(SceneFile, MaterialKeysOverrideEveryMaterialOfAMesh) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  std::string box = test::shared_path("assets/obj_tricky_tinyobjloader/cornell_box.obj");
  auto scene =
      load_scene_file(write_scene("override", R"({"objects": [{"mesh": ")" + box +
                                                  R"(", "material": {"ks": [0.5, 0.5, 0.5]}}]})"),
                      LoadOptions{});
  ASSERT_GE(scene->materials.size(), 3u);
  bool kd_differs = false;
  for (const Material& m : scene->materials) {
    EXPECT_EQ(m.ks, glm::vec3(0.5f));  // replaced everywhere
    kd_differs = kd_differs || m.kd != scene->materials[1].kd;
  }
  EXPECT_TRUE(kd_differs);  // the MTL's own Kd values are kept
}

TEST(SceneFile, MissingTextureWarnsOrFailsWhenStrict) {
  std::string json =
      R"({"objects": [{"primitive": "plane", "material": {"map_kd": "missing.png"}}]})";
  auto scene = load_scene_file(write_scene("missing_texture", json), LoadOptions{});
  ASSERT_EQ(scene->warnings.size(), 1u);
  EXPECT_NE(scene->warnings[0].find("missing.png"), std::string::npos);
  EXPECT_EQ(scene->materials[0].map_kd, -1);  // the neutral default: no map
  LoadOptions strict;
  strict.strict = true;
  EXPECT_THROW(load_scene_file(write_scene("missing_texture_strict", json), strict), InputError);
}

// Every generated primitive: outward normals, faces wound counter-clockwise seen from outside.
void expect_closed_outward(const MeshGeometry& mesh) {
  for (size_t t = 0; t < mesh.indices.size() / 3; ++t) {
    glm::vec3 p0 = mesh.positions[mesh.indices[t * 3]],
              p1 = mesh.positions[mesh.indices[t * 3 + 1]],
              p2 = mesh.positions[mesh.indices[t * 3 + 2]];
    glm::vec3 face = glm::cross(p1 - p0, p2 - p0);
    if (glm::length(face) < 1e-9f) continue;  // pole triangles
    EXPECT_GT(glm::dot(face, mesh.normals[mesh.indices[t * 3]]), 0.0f) << "triangle " << t;
  }
}

TEST(Primitives, ShapesAreWoundOutwards) {
  MeshGeometry sphere = make_sphere(0.5f, 16, 8);
  EXPECT_EQ(sphere.indices.size() / 3, 2u * 16 * 8);
  expect_closed_outward(sphere);
  for (size_t i = 0; i < sphere.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(sphere.positions[i]), 0.5f, 1e-5);
    EXPECT_GT(glm::dot(sphere.normals[i], sphere.positions[i]), 0.0f);
  }
  MeshGeometry cube = make_cube(glm::vec3(2.0f));
  EXPECT_EQ(cube.indices.size() / 3, 12u);
  expect_closed_outward(cube);
  EXPECT_EQ(cube.bounds_max, glm::vec3(1.0f));
  MeshGeometry torus = make_torus(1.0f, 0.25f, 24, 12);
  EXPECT_EQ(torus.indices.size() / 3, 2u * 24 * 12);
  expect_closed_outward(torus);
  MeshGeometry plane = make_plane({4.0f, 2.0f}, {3.0f, 1.0f});
  EXPECT_EQ(plane.indices.size() / 3, 2u);
  expect_closed_outward(plane);
  EXPECT_EQ(plane.bounds_min, glm::vec3(-2.0f, 0.0f, -1.0f));
  // u runs along +X, v along -Z.
  for (size_t i = 0; i < plane.positions.size(); ++i) {
    EXPECT_FLOAT_EQ(plane.uvs[i].x, (plane.positions[i].x / 4.0f + 0.5f) * 3.0f);
    EXPECT_FLOAT_EQ(plane.uvs[i].y, (0.5f - plane.positions[i].z / 2.0f) * 1.0f);
  }
}

TEST(Primitives, CheckerHasBrightOriginSquare) {
  Texture checker = make_checker_texture();
  EXPECT_EQ(checker.width(), kCheckerSquares * kCheckerSquareTexels);
  EXPECT_EQ(checker.levels[0].texels[0].r, 1.0f);
  EXPECT_EQ(checker.levels[0].texels[kCheckerSquareTexels].r, kCheckerDark);
  EXPECT_EQ(checker.levels.size(), 9u);  // 256 → 1
}

TEST(MipChain, OddSizesJoinTheLastBox) {
  // A 5×3 level of values 0..14 (row-major): level 1 is 2×1, level 2 is 1×1.
  Texture texture;
  TextureLevel base;
  base.width = 5;
  base.height = 3;
  for (int i = 0; i < 15; ++i) base.texels.push_back(glm::vec4(float(i)));
  texture.levels.push_back(base);
  build_mip_chain(texture);
  ASSERT_EQ(texture.levels.size(), 3u);
  EXPECT_EQ(texture.levels[1].width, 2);
  EXPECT_EQ(texture.levels[1].height, 1);
  // Texel 0 covers columns 0-1, texel 1 columns 2-4; both take all 3 rows (height 3 → 1).
  EXPECT_FLOAT_EQ(texture.levels[1].texels[0].r, (0 + 1 + 5 + 6 + 10 + 11) / 6.0f);
  EXPECT_FLOAT_EQ(texture.levels[1].texels[1].r, (2 + 3 + 4 + 7 + 8 + 9 + 12 + 13 + 14) / 9.0f);
  EXPECT_EQ(texture.levels[2].width, 1);
  EXPECT_FLOAT_EQ(texture.levels[2].texels[0].r,
                  (texture.levels[1].texels[0].r + texture.levels[1].texels[1].r) / 2.0f);
}

TEST(BareModel, IsFramedAndLit) {
  std::string dir = test::scratch_dir("bare_model");
  std::ofstream(dir + "/tri.obj") << "v 10 0 0\nv 14 0 0\nv 10 3 -2\nf 1 2 3\n";
  auto scene = load_bare_model(dir + "/tri.obj", LoadOptions{});
  // Lit by the rig, which moves with the camera, not by lights fixed in the world (SPEC §2).
  EXPECT_TRUE(scene->lights.empty());
  EXPECT_EQ(scene->options.light_rig, LightRig::kStudio);
  EXPECT_EQ(scene->options.cull, CullMode::kNone);
  EXPECT_TRUE(scene->camera.fit_depth_range);
  glm::vec3 eye(scene->camera.position[0], scene->camera.position[1], scene->camera.position[2]);
  glm::vec3 target(scene->camera.look_at[0], scene->camera.look_at[1], scene->camera.look_at[2]);
  glm::mat4 vp = glm::perspective(glm::radians(scene->camera.fov_y_degrees), 1280.0f / 720.0f,
                                  scene->camera.near_plane, scene->camera.far_plane) *
                 glm::lookAt(eye, target, glm::vec3(0, 1, 0));
  for (glm::vec3 p : {glm::vec3(10, 0, 0), glm::vec3(14, 0, 0), glm::vec3(10, 3, -2)}) {
    glm::vec4 c = vp * glm::vec4(p, 1.0f);
    EXPECT_LT(std::abs(c.x / c.w), 1.0f);
    EXPECT_LT(std::abs(c.y / c.w), 1.0f);
    EXPECT_LT(std::abs(c.z / c.w), 1.0f);  // between near and far
  }
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// Linear, not quadratic (issue 21): 50k keys took 8 s when each key was compared with every
// earlier one, and 40k objects 9 s when the triangle limit summed every object again.
TEST(LoaderScaling, HalfAMillionJsonKeysParseInUnderTwoSeconds) {
  std::string text = "{";
  for (int i = 0; i < 500000; ++i) text += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
  text += "}";
  size_t members = 0;
  const double seconds =
      test::cpu_seconds([&] { members = parse_json(text, "s.json").members.size(); });
  EXPECT_EQ(members, 500000u);
  test::expect_under_two_seconds(seconds, "500k JSON keys");
  // A duplicate among many keys is still found, on its line.
  text.back() = ',';
  text += "\n\"k7\":1}";
  try {
    parse_json(text, "s.json");
    FAIL() << "a duplicate key was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "s.json:2: duplicate key \"k7\"");
  }
}

TEST(LoaderScaling, TwoHundredThousandObjectsLoadInUnderTwoSeconds) {
  std::string text = "{\"objects\": [";
  for (int i = 0; i < 200000; ++i) text += std::string(i ? "," : "") + "{\"primitive\": \"cube\"}";
  text += "]}";
  size_t objects = 0;
  const double seconds = test::cpu_seconds(
      [&] { objects = load_scene_text(text, "s.json", LoadOptions{})->objects.size(); });
  EXPECT_EQ(objects, 200000u);
  test::expect_under_two_seconds(seconds, "200k objects");
}

}  // namespace
}  // namespace facet
