// The defaults of SPEC §2 and §3 (issue 16), through the public API on files written here:
// concave faces cover their own area, a transparent background's alpha is the covered share of
// the samples, --up-axis stands a Z-up model upright, an orthographic camera shows what its
// height says, degenerate cameras are refused and a parallel up is replaced, and pictures that
// are probably wrong come with their warning. Expected values are hand computations.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "facet/facet.h"
#include "support/test_support.h"

namespace facet {
namespace {

struct Point2 {
  double x, y;
};

double polygon_area(const std::vector<Point2>& p) {
  double twice = 0;
  for (size_t i = 0; i < p.size(); ++i)
    twice += p[i].x * p[(i + 1) % p.size()].y - p[(i + 1) % p.size()].x * p[i].y;
  return std::abs(twice) / 2;
}

// One face in the plane z = 0, as an OBJ in a scratch folder.
std::string polygon_obj(const std::string& name, const std::vector<Point2>& p) {
  const std::string path = test::scratch_dir("defaults_" + name) + "/" + name + ".obj";
  std::ofstream obj(path);
  obj.precision(9);
  for (const Point2& q : p) obj << "v " << q.x << " " << q.y << " 0\n";
  obj << "f";
  for (size_t i = 1; i <= p.size(); ++i) obj << " " << i;
  obj << "\n";
  return path;
}

// An orthographic camera looking down -Z at (cx, cy), `height` tall.
void look_down_z(Camera& camera, double cx, double cy, double height) {
  camera.projection = Projection::kOrthographic;
  camera.ortho_height = float(height);
  camera.position = {float(cx), float(cy), 5};
  camera.look_at = {float(cx), float(cy), 0};
  camera.up = {0, 1, 0};
}

int covered_pixels(const Framebuffer& frame) {
  int covered = 0;
  for (float depth : frame.depth) covered += depth < 1.0f;
  return covered;
}

std::vector<Point2> c_ring() {  // the issue's 64-corner concave ring: 350° of an annulus
  std::vector<Point2> p;
  for (int i = 0; i < 32; ++i) {
    const double a = (5 + 350.0 * i / 31) * std::numbers::pi / 180;
    p.push_back({std::cos(a), std::sin(a)});
  }
  for (int i = 0; i < 32; ++i) {
    const double a = (355 - 350.0 * i / 31) * std::numbers::pi / 180;
    p.push_back({0.9 * std::cos(a), 0.9 * std::sin(a)});
  }
  return p;
}

// Acceptance 5: at 1024², each concave face covers its true area within 1% (a fan of the ring
// covers 13 times it).
TEST(ConcaveFaces, CoverTheirOwnAreaAt1024) {
  std::vector<Point2> star;
  for (int i = 0; i < 10; ++i) {
    const double a = i * std::numbers::pi / 5, r = i % 2 ? 0.38 : 1.0;
    star.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const std::vector<Point2> l = {{0, 0}, {2, 0}, {2, 0.5}, {0.5, 0.5}, {0.5, 2}, {0, 2}};
  const std::vector<Point2> comb = {{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1},
                                    {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (const auto& [name, polygon] : std::vector<std::pair<std::string, std::vector<Point2>>>{
           {"ring", c_ring()}, {"star", star}, {"l_shape", l}, {"comb", comb}}) {
    SCOPED_TRACE(name);
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (const Point2& q : polygon) {
      lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x);
      lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
    }
    Scene scene = Scene::load(polygon_obj(name, polygon));
    scene.options().width = scene.options().height = 1024;
    const double height = 1.1 * std::max(hi_x - lo_x, hi_y - lo_y);
    look_down_z(scene.camera(), (lo_x + hi_x) / 2, (lo_y + hi_y) / 2, height);
    Renderer renderer;
    Framebuffer frame;
    renderer.render(scene, frame);
    const double pixel = height / 1024;
    const double area = covered_pixels(frame) * pixel * pixel, truth = polygon_area(polygon);
    EXPECT_NEAR(area, truth, 0.01 * truth);
    std::printf("  %s (%zu corners): %.5f covered, %.5f true (%+.3f%%)\n", name.c_str(),
                polygon.size(), area, truth, 100 * (area / truth - 1));
  }
}

// Acceptance 6: over a transparent background at MSAA 4, a pixel's alpha is 255 × its covered
// samples / 4, rounded (0, 64, 128, 191, 255), and a fully covered pixel keeps its colour.
TEST(TransparentBackground, AlphaIsTheCoveredShareOfTheSamples) {
  // World units are pixels: a 64² image of an orthographic camera 64 tall centred on (32, 32),
  // so window x = world x and window y = 64 - world y. The edge from A to B (on the 1/256 grid
  // the rasterizer snaps to) cuts the picture; the third corner is far off to the right.
  const double ax = 20 + 26 / 256.0, ay = -40, bx = 36 + 102 / 256.0, by = 104;
  const std::string path = test::scratch_dir("defaults_transparent") + "/half.obj";
  {
    std::ofstream obj(path);
    obj.precision(12);
    obj << "v " << ax << " " << ay << " 0\nv 400 30 0\nv " << bx << " " << by << " 0\nf 1 2 3\n";
  }
  Scene scene = Scene::load(path);
  scene.options().width = scene.options().height = 64;
  scene.options().msaa = 4;
  look_down_z(scene.camera(), 32, 32, 64);
  Renderer renderer;
  Framebuffer opaque, clear;
  renderer.render(scene, opaque);
  scene.options().transparent_background = true;
  renderer.render(scene, clear);
  // SPEC §4's 4× positions in 1/16 pixel from the centre; window y grows downwards.
  const int offsets[4][2] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
  const double wax = ax, way = 64 - ay, wbx = bx, wby = 64 - by;
  int seen[5] = {0, 0, 0, 0, 0};
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      int covered = 0;
      bool tie = false;
      for (const auto& o : offsets) {
        const double sx = x + 0.5 + o[0] / 16.0, sy = y + 0.5 + o[1] / 16.0;
        // The side of the line A→B the far corner (400, 64 - 30) is on is inside.
        const double side = (wbx - wax) * (sy - way) - (wby - way) * (sx - wax);
        const double inside = (wbx - wax) * (34 - way) - (wby - way) * (400 - wax);
        tie |= side == 0;
        covered += (side > 0) == (inside > 0);
      }
      if (tie) continue;
      const size_t at = (size_t(y) * 64 + x) * 4;
      const int expected[5] = {0, 64, 128, 191, 255};
      EXPECT_EQ(int(clear.rgba8[at + 3]), expected[covered]) << x << "," << y;
      EXPECT_EQ(int(opaque.rgba8[at + 3]), 255);
      for (int c = 0; c < 3; ++c) {
        if (covered == 4) {
          EXPECT_EQ(clear.rgba8[at + c], opaque.rgba8[at + c]);
        } else if (covered == 0) {
          EXPECT_EQ(clear.rgba8[at + c], 0);
        }
      }
      ++seen[covered];
    }
  }
  for (int k = 0; k <= 4; ++k) EXPECT_GT(seen[k], 0) << k << " covered samples never seen";
}

// Acceptance 8: a box 1 wide, 2 deep and 5 tall along Z stands 5 tall along Y with --up-axis +Z,
// its front (-Y in the file) towards +Z, where the default camera stands.
TEST(UpAxis, ZUpBoxStandsUpright) {
  const std::string path = test::scratch_dir("defaults_up_axis") + "/box.obj";
  {
    std::ofstream obj(path);
    for (int i = 0; i < 8; ++i)
      obj << "v " << (i & 1) << " " << (i & 2 ? 2 : 0) << " " << (i & 4 ? 5 : 0) << "\n";
    obj << "f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n";
  }
  LoadOptions options;
  options.up_axis = Axis::kPlusZ;
  const SceneInfo info = Scene::load(path, options).info();
  EXPECT_FLOAT_EQ(info.bounds_max[1] - info.bounds_min[1], 5.0f);
  EXPECT_FLOAT_EQ(info.bounds_max[2] - info.bounds_min[2], 2.0f);
  EXPECT_FLOAT_EQ(info.bounds_max[2], 0.0f);  // file y in [0, 2] → world z in [-2, 0]
  // The picture: taller than wide.
  Scene scene = Scene::load(path, options);
  scene.options().width = scene.options().height = 128;
  scene.frame(Orbit{0, 0, 0});
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);
  int top = 128, bottom = -1, left = 128, right = -1;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x)
      if (frame.depth[size_t(y) * 128 + x] < 1.0f) {
        top = std::min(top, y), bottom = std::max(bottom, y);
        left = std::min(left, x), right = std::max(right, x);
      }
  EXPECT_GT(bottom - top, 3 * (right - left));
}

// An orthographic camera `height` tall shows a square of side s as (s / height · H)² pixels,
// whatever its distance.
TEST(Orthographic, ShowsWhatItsHeightSays) {
  const std::string path =
      polygon_obj("ortho_square", {{-0.25, -0.25}, {0.25, -0.25}, {0.25, 0.25}, {-0.25, 0.25}});
  Scene scene = Scene::load(path);
  scene.options().width = 200;
  scene.options().height = 100;
  Renderer renderer;
  Framebuffer frame;
  for (float distance : {1.0f, 40.0f}) {
    look_down_z(scene.camera(), 0, 0, 2.0);
    scene.camera().position[2] = distance;
    renderer.render(scene, frame);
    EXPECT_EQ(covered_pixels(frame), 25 * 25) << "at distance " << distance;
  }
}

std::string warnings_of(Scene& scene) {
  scene.options().width = 64;
  scene.options().height = 48;
  Renderer renderer;
  Framebuffer frame;
  std::string all;
  for (const std::string& w : renderer.render(scene, frame).warnings) all += w + "\n";
  return all;
}

std::string scene_file(const std::string& name, const std::string& json) {
  const std::string path = test::scratch_dir("defaults_" + name) + "/scene.json";
  std::ofstream(path) << json;
  return path;
}

// Acceptance 4 (the API half; tests/cli has the exit codes): each empty result has its warning.
TEST(FrameWarnings, EmptyResultsAreNeverSilent) {
  struct Case {
    const char *name, *json, *expected;
  };
  const Case cases[] = {
      {"no_objects", R"({"ambient": [1, 1, 1]})", "nothing to draw: the scene has no triangles"},
      {"no_light", R"({"objects": [{"primitive": "cube"}]})", "no light, ambient or emission"},
      {"scale_0", R"({"ambient": [1, 1, 1], "objects": [{"primitive": "cube", "scale": 0}]})",
       "no triangle is visible"},
      {"behind", R"({"ambient": [1, 1, 1], "camera": {"position": [0, 0, 5], "look_at": [0, 0, 9]},
                     "objects": [{"primitive": "cube"}]})",
       "no triangle is visible: all 12 triangles are culled"},
      // A plane seen exactly edge-on: every triangle has no area on screen.
      {"edge_on", R"({"ambient": [1, 1, 1], "camera": {"position": [0, 0, 5]},
                      "objects": [{"primitive": "plane"}]})",
       "no triangle is visible"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = scene_file(c.name, c.json);
    Scene scene = Scene::load(path);
    const std::string warnings = warnings_of(scene);
    EXPECT_NE(warnings.find(c.expected), std::string::npos) << warnings;
    EXPECT_EQ(warnings.rfind(path + ": ", 0), 0u) << "names the scene file: " << warnings;
  }
  // A single back-facing triangle with cull: back, and the same with cull: none, which shows it.
  const std::string dir = test::scratch_dir("defaults_back_face");
  std::ofstream(dir + "/tri.obj") << "v 0 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\n";  // clockwise from +Z
  const std::string scene_path = dir + "/scene.json";
  std::ofstream(scene_path) << "{\"ambient\": [1, 1, 1], \"objects\": [{\"mesh\": \"tri.obj\"}]}";
  Scene scene = Scene::load(scene_path);
  EXPECT_NE(warnings_of(scene).find("all 1 triangles are culled"), std::string::npos);
  scene.options().cull = CullMode::kNone;
  EXPECT_EQ(warnings_of(scene), "");
  // Lights of any kind count: the rig, ambient, emission.
  Scene dark = Scene::load(scene_file("rig", R"({"objects": [{"primitive": "cube"}]})"));
  dark.options().light_rig = LightRig::kHeadlight;
  EXPECT_EQ(warnings_of(dark), "");
  Scene glowing = Scene::load(scene_file(
      "emission", R"({"objects": [{"primitive": "cube", "material": {"ke": [1, 0, 0]}}]})"));
  EXPECT_EQ(warnings_of(glowing), "");
}

// Acceptance 3 (the API half): every degenerate camera is refused by name; an up parallel to
// the view is replaced by the axis least aligned with it, and the top-down picture shows the model.
TEST(Cameras, DegenerateOnesAreRefusedAndAParallelUpIsReplaced) {
  const std::vector<std::pair<Camera, std::string>> cases = [] {
    std::vector<std::pair<Camera, std::string>> c;
    Camera same;
    same.position = same.look_at = {1, 2, 3};
    c.push_back(
        {same, "\"position\" and \"look_at\" are the same point: the camera looks nowhere"});
    Camera zero_up;
    zero_up.up = {0, 0, 0};
    c.push_back({zero_up, "\"up\" must not be zero"});
    Camera nan;
    nan.look_at[1] = NAN;
    c.push_back({nan, "\"look_at\" must be finite"});
    Camera fov;
    fov.fov_y_degrees = 180;
    c.push_back({fov, "\"fov_y\" must be in (0, 180)"});
    Camera planes;
    planes.near_plane = 5;
    planes.far_plane = 5;
    c.push_back({planes, "\"far\" must be greater than \"near\""});
    Camera near;
    near.near_plane = 0;
    c.push_back({near, "\"near\" must be finite and > 0"});
    Camera ortho;
    ortho.projection = Projection::kOrthographic;
    ortho.ortho_height = 0;
    c.push_back({ortho, "\"ortho_height\" must be finite and > 0"});
    return c;
  }();
  for (const auto& [camera, message] : cases) {
    SCOPED_TRACE(message);
    Camera copy = camera;
    try {
      check_camera(copy);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
  Camera top_down;
  top_down.position = {0, 5, 0};
  const std::string warning = check_camera(top_down);
  EXPECT_EQ(warning, "\"up\" (0, 1, 0) is parallel to the view direction; using (0, 0, -1)");
  EXPECT_EQ(top_down.up, (Vec3{0, 0, -1}));
  Camera below;
  below.position = {0, -5, 0};
  check_camera(below);
  EXPECT_EQ(below.up, (Vec3{0, 0, 1}));

  // The render does the same, with the warning, and the cube shows.
  Scene scene = Scene::load(scene_file("top_down", R"({"ambient": [1, 1, 1],
      "objects": [{"primitive": "cube"}]})"));
  scene.camera().position = {0, 5, 0};
  scene.options().width = scene.options().height = 32;
  Renderer renderer;
  Framebuffer frame;
  const FrameStats stats = renderer.render(scene, frame);
  ASSERT_EQ(stats.warnings.size(), 1u);
  EXPECT_NE(stats.warnings[0].find("is parallel to the view direction"), std::string::npos);
  EXPECT_GT(covered_pixels(frame), 20);  // the unit cube's top, 4.5 away: about 38 pixels
}

// A bare model's near and far follow the camera: from inside its bounding sphere, from far away
// and from behind where the automatic camera stood, it shows.
TEST(Cameras, BareModelDepthRangeFollowsTheCamera) {
  const std::string path = test::scratch_dir("defaults_fit") + "/cube.obj";
  {
    std::ofstream obj(path);
    for (int i = 0; i < 8; ++i)
      obj << "v " << (i & 1 ? 1 : -1) << " " << (i & 2 ? 1 : -1) << " " << (i & 4 ? 1 : -1) << "\n";
    obj << "f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n";
  }
  Scene scene = Scene::load(path);
  scene.options().width = scene.options().height = 32;
  Renderer renderer;
  Framebuffer frame;
  for (const Vec3& eye : {Vec3{0, 0, 6}, Vec3{0, 0, -6}, Vec3{30, 20, 10}, Vec3{0.5f, 0, 3}}) {
    scene.camera().position = eye;
    scene.camera().look_at = {0, 0, 0};
    const FrameStats stats = renderer.render(scene, frame);
    EXPECT_GT(covered_pixels(frame), 0) << eye[0] << "," << eye[1] << "," << eye[2];
    EXPECT_TRUE(stats.warnings.empty());
  }
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// PLY vertex colours multiply the diffuse colour (SPEC §3 via issue 16): under ambient light 1
// alone, L = 0.8 · decode(c) per channel, on the SIMD shade path (trilinear) and on the scalar
// one (anisotropic filtering is not vectorised), and where two meshes are drawn only one of
// which has colours, the other stays grey.
TEST(VertexColours, MultiplyTheDiffuseColour) {
  const std::string dir = test::scratch_dir("defaults_vertex_colours");
  std::ofstream(dir + "/tri.ply")
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "-1 -1 0 255 128 0\n1 -1 0 255 128 0\n0 1 0 255 128 0\n3 0 1 2\n";
  std::ofstream(dir + "/scene.json")
      << R"({"ambient": [1, 1, 1], "image": {"width": 32, "height": 32},
             "camera": {"position": [0, 0, 3]},
             "objects": [{"mesh": "tri.ply"},
                         {"primitive": "cube", "size": 0.2, "translate": [0.8, 0.8, 0]}]})";
  const auto srgb8 = [](double linear) {
    const double e =
        linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    return int(std::floor(e * 255 + 0.5));
  };
  const double half = std::pow((128 / 255.0 + 0.055) / 1.055, 2.4);  // sRGB 128 decoded
  for (TextureFilter filter : {TextureFilter::kTrilinear, TextureFilter::kAnisotropic}) {
    SCOPED_TRACE(enum_name(filter));
    Scene scene = Scene::load(dir + "/scene.json");
    scene.options().filter = filter;
    Renderer renderer;
    Framebuffer frame;
    renderer.render(scene, frame);
    const uint8_t* centre = &frame.rgba8[(16 * 32 + 16) * 4];
    EXPECT_EQ(int(centre[0]), srgb8(0.8));
    EXPECT_EQ(int(centre[1]), srgb8(0.8 * half));
    EXPECT_EQ(int(centre[2]), 0);
    // The cube (pixel 24, 8 sees its front face at x 0.89, y 0.78): no colours, plain grey.
    const uint8_t* cube = &frame.rgba8[(8 * 32 + 24) * 4];
    for (int c = 0; c < 3; ++c) EXPECT_EQ(int(cube[c]), srgb8(0.8)) << c;
  }
}

}  // namespace
}  // namespace facet

namespace facet {
namespace {

// Acceptance 7: one mesh (positions only) as OBJ, ASCII PLY, binary little- and big-endian PLY,
// ASCII and binary STL renders to the same bytes from each.
TEST(ModelFormats, OneMeshRendersTheSameFromEveryFormat) {
  // An octahedron squashed and turned so no face is axis-aligned, with awkward coordinates.
  std::vector<std::array<float, 3>> v = {{1.1f, 0.13f, 0.2f},  {-0.9f, -0.1f, 0.05f},
                                         {0.07f, 1.3f, -0.2f}, {0.1f, -1.21f, 0.3f},
                                         {0.15f, 0.2f, 0.77f}, {-0.2f, 0.05f, -0.83f}};
  const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                           {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const std::string dir = test::scratch_dir("defaults_formats");
  auto text = [&](const std::string& name, const std::string& body) {
    std::ofstream(dir + "/" + name, std::ios::binary) << body;
    return dir + "/" + name;
  };
  auto put = [](std::string& out, const void* value, size_t size, bool big_endian) {
    const char* bytes = static_cast<const char*>(value);
    for (size_t i = 0; i < size; ++i) out += bytes[big_endian ? size - 1 - i : i];
  };
  std::ostringstream obj, ascii_ply, ascii_stl;
  obj.precision(9);
  ascii_ply.precision(9);
  ascii_stl.precision(9);
  ascii_ply << "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
               "property float z\nelement face 8\nproperty list uchar int vertex_indices\n"
               "end_header\n";
  ascii_stl << "solid octahedron\n";
  for (const auto& p : v) {
    obj << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    ascii_ply << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  std::string binary_stl(80, ' ');
  const uint32_t count = 8;
  put(binary_stl, &count, 4, false);
  std::string binary_ply[2];
  for (int big = 0; big < 2; ++big) {
    binary_ply[big] = std::string("ply\nformat binary_") + (big ? "big" : "little") +
                      "_endian 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 8\nproperty list uchar int vertex_indices\n"
                      "end_header\n";
    for (const auto& p : v)
      for (float c : p) put(binary_ply[big], &c, 4, big);
    for (const auto& f : faces) {
      binary_ply[big] += char(3);
      for (int i : f) put(binary_ply[big], &i, 4, big);
    }
  }
  for (const auto& f : faces) {
    obj << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
    ascii_ply << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
    ascii_stl << " facet normal 0 0 0\n  outer loop\n";
    const float zero[3] = {0, 0, 0};
    put(binary_stl, zero, 12, false);
    for (int i : f) {
      ascii_stl << "   vertex " << v[i][0] << " " << v[i][1] << " " << v[i][2] << "\n";
      put(binary_stl, v[i].data(), 12, false);
    }
    ascii_stl << "  endloop\n endfacet\n";
    binary_stl += std::string(2, '\0');
  }
  ascii_stl << "endsolid octahedron\n";
  const std::vector<std::string> paths = {
      text("m.obj", obj.str()),           text("ascii.ply", ascii_ply.str()),
      text("le.ply", binary_ply[0]),      text("be.ply", binary_ply[1]),
      text("ascii.stl", ascii_stl.str()), text("binary.stl", binary_stl)};
  Renderer renderer;
  Framebuffer first, frame;
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    Scene scene = Scene::load(path);
    scene.options().width = 96;
    scene.options().height = 72;
    scene.options().msaa = 4;
    const FrameStats stats = renderer.render(scene, path == paths[0] ? first : frame);
    EXPECT_EQ(stats.triangles_in, 8u);
    if (path == paths[0]) continue;
    EXPECT_TRUE(frame.rgba8 == first.rgba8) << "differs from the OBJ's picture";
    EXPECT_TRUE(frame.depth == first.depth);
  }
  EXPECT_GT(std::count_if(first.depth.begin(), first.depth.end(), [](float d) { return d < 1; }),
            500);
}

}  // namespace
}  // namespace facet
