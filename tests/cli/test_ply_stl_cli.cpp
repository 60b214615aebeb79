// `facet render` on PLY and STL models: every shared PLY/STL asset renders to a PNG that shows
// the model; a scene file takes .ply and .stl meshes (any case of the extension); hostile PLY
// and STL files exit 2 with one "error: FILE…" line and write nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_process.h"
#include "io/image_io.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

using facet::test::RunResult;

void write_file(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

template <class T>
void put(std::string& out, T value) {
  const auto* b = reinterpret_cast<const unsigned char*>(&value);
  for (size_t i = 0; i < sizeof value; ++i) out += char(b[i]);  // little-endian (x86-64)
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

std::string describe(const RunResult& r) {
  return "exit code: " + std::to_string(r.exit_code) + "\nstderr: [" + r.err.substr(0, 2000) + "]";
}

// Pixels that differ from the top-left one (the background, for a framed model).
size_t model_pixels(const facet::Image8& image) {
  size_t count = 0;
  const size_t stride = size_t(image.channels);
  for (size_t i = 0; i < image.pixels.size(); i += stride)
    if (std::memcmp(&image.pixels[i], &image.pixels[0], stride) != 0) ++count;
  return count;
}

// Two triangles sharing an edge: the PLY and the STL forms.
const char kAsciiPly[] =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "-1 -1 0 255 0 0\n1 -1 0 0 255 0\n1 1 0 0 0 255\n-1 1 0 255 255 255\n4 0 1 2 3\n";

std::string binary_stl() {
  std::string out(80, ' ');
  put(out, uint32_t(2));
  const float corners[2][9] = {{-1, -1, 0, 1, -1, 0, 1, 1, 0}, {-1, -1, 0, 1, 1, 0, -1, 1, 0}};
  for (const auto& facet : corners) {
    for (int k = 0; k < 3; ++k) put(out, 0.0f);
    for (float v : facet) put(out, v);
    put(out, uint16_t(0));
  }
  return out;
}

TEST(PlyStlCli, EverySharedModelRendersAPicture) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const fs::path dir = facet::test::scratch_dir("ply_stl_render");
  const fs::path io = facet::test::scratch_dir("ply_stl_render.io");
  size_t found = 0;
  for (const char* folder : {"ply_scans", "ply_stanford_bunny", "stl_models"}) {
    const fs::path assets = facet::test::shared_path(std::string("assets/") + folder);
    for (const auto& entry : fs::directory_iterator(assets)) {
      std::string extension = entry.path().extension().string();
      for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (extension != ".ply" && extension != ".stl") continue;
      SCOPED_TRACE(entry.path().string());
      ++found;
      const std::string out = entry.path().stem().string() + ".png";
      const RunResult r =
          facet::test::run_facet({"render", entry.path().string(), "-o", out, "--size", "256x192"},
                                 dir.string(), io.string());
      ASSERT_EQ(r.exit_code, 0) << describe(r);
      const facet::Image8 image = facet::load_image((dir / out).string(), facet::Limits{});
      EXPECT_EQ(image.width, 256);
      EXPECT_EQ(image.height, 192);
      // The model is in the picture: not every pixel is the background. Without culling
      // (SPEC §2's choice for bare models), so that a scan seen from behind shows too.
      const RunResult all =
          facet::test::run_facet({"render", entry.path().string(), "-o", "all_" + out, "--size",
                                  "256x192", "--cull", "none"},
                                 dir.string(), io.string());
      ASSERT_EQ(all.exit_code, 0) << describe(all);
      EXPECT_GT(model_pixels(facet::load_image((dir / ("all_" + out)).string(), facet::Limits{})),
                256u * 192 / 50);
    }
  }
  EXPECT_EQ(found, 9u);
}

TEST(PlyStlCli, SceneFilesTakePlyAndStlMeshes) {
  const fs::path dir = facet::test::scratch_dir("ply_stl_scene");
  const fs::path io = facet::test::scratch_dir("ply_stl_scene.io");
  write_file(dir / "models/quad.PLY", kAsciiPly);
  write_file(dir / "models/quad.Stl", binary_stl());
  write_file(dir / "scene.json",
             "{\"image\": {\"width\": 64, \"height\": 48},\n"
             " \"camera\": {\"position\": [0, 0, 6]},\n"
             " \"lights\": [{\"type\": \"directional\", \"direction\": [0, 0, -1]}],\n"
             " \"objects\": [{\"mesh\": \"models/quad.PLY\", \"translate\": [-1.2, 0, 0]},\n"
             "             {\"mesh\": \"models/quad.Stl\", \"translate\": [1.2, 0, 0],\n"
             "              \"normals\": \"smooth\"}]}\n");
  const RunResult r = facet::test::run_facet({"render", "scene.json", "-o", "out.png", "--strict"},
                                             dir.string(), io.string());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(r.err, "");
  const facet::Image8 image = facet::load_image((dir / "out.png").string(), facet::Limits{});
  EXPECT_GT(model_pixels(image), 300u);  // two quads of about 14 × 14 pixels

  // Bare models too, whatever the case of the extension; an unknown one names the three.
  for (const char* model : {"models/quad.PLY", "models/quad.Stl"}) {
    const RunResult bare = facet::test::run_facet(
        {"render", model, "-o", "bare.png", "--size", "32x24"}, dir.string(), io.string());
    EXPECT_EQ(bare.exit_code, 0) << model << "\n" << describe(bare);
  }
  write_file(dir / "models/quad.xyz", kAsciiPly);
  write_file(dir / "other.json", "{\"objects\": [{\"mesh\": \"models/quad.xyz\"}]}\n");
  const RunResult unknown =
      facet::test::run_facet({"render", "other.json", "-o", "x.png"}, dir.string(), io.string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("models/quad.xyz: unknown model type \".xyz\" (expected .obj, .ply "
                             "or .stl)"),
            std::string::npos)
      << describe(unknown);
  const RunResult bare_unknown = facet::test::run_facet(
      {"render", "models/quad.xyz", "-o", "x.png"}, dir.string(), io.string());
  EXPECT_EQ(bare_unknown.err,
            "error: models/quad.xyz: unknown input type (expected a .json scene or an .obj, .ply "
            "or .stl model)\n");
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(PlyStlCli, HostileFilesExitTwoWithOneLineAndNoOutput) {
  std::string truncated =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n" +
      std::string(36, '\0');
  put(truncated, uint8_t(3));
  truncated += std::string(8, '\0');
  const std::string huge =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1099511627776\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n" +
      std::string(100, '\x7f');
  const std::string stl = binary_stl();
  const std::string triangle_ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto loop = [](const std::string& vertices) {
    return "solid s\nfacet normal 0 0 1\nouter loop\n" + vertices +
           "endloop\nendfacet\nendsolid s\n";
  };
  const struct {
    std::string file, bytes, error;  // error: what stderr starts with after "error: "
  } cases[] = {
      {"truncated.ply", truncated, "truncated.ply: face 0: a list of 3 ints needs 12 bytes"},
      {"huge.ply", huge, "huge.ply:3: element 'vertex' declares 1099511627776 records"},
      {"index.ply", std::string(kAsciiPly).substr(0, sizeof kAsciiPly - 1 - 10) + "4 0 1 2 9\n",
       "index.ply:17: face 0: vertex index 9 out of range (4 vertices)"},
      {"random.PLY", std::string(3000, '\xA5'), "random.PLY:1: not a PLY file"},
      {"count.stl", stl.substr(0, stl.size() - 2),
       "count.stl: neither ASCII STL (no 'solid') nor binary STL"},
      {"loop.stl",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
       "endfacet\nendsolid s\n",
       "loop.stl:7: expected 'endloop' after the third vertex, found 'endfacet'"},
      {"empty.stl", "", "empty.stl: empty file"},
      {"format.ply", "ply\nformat ascii 2.0\nelement vertex 0\nend_header\n",
       "format.ply:2: unsupported PLY version '2.0'"},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
       "noend.ply:4: the file ends inside the header"},
      {"nan.ply", triangle_ply + "0 0 0\nnan 1 0\n0 1 0\n3 0 1 2\n",
       "nan.ply:11: vertex 1: x is not a finite number"},
      {"negative.ply", triangle_ply + "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n",
       "negative.ply:13: face 0: -3 is out of the range of a uchar"},
      {"two.ply", triangle_ply + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "two.ply:13: face 0: a face needs at least 3 corners"},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n0\n",
       "type.ply:4: unknown property type 'float128'"},
      {"novertex.ply",
       "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\n"
       "end_header\n",
       "novertex.ply:5: the header declares no vertex element"},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nend_header\n1\n",
       "noxyz.ply:3: the vertex element has no 'x' property"},
      {"vertex2.stl", loop("vertex 0 0\nvertex 1 0 0\nvertex 0 1 0\n"),
       "vertex2.stl:4: 'vertex' takes 3 numbers, this line has 2"},
      {"four.stl", loop("vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n"),
       "four.stl:7: a loop with more than 3 vertices"},
      {"inf.stl", loop("vertex 0 0 0\nvertex inf 0 0\nvertex 0 1 0\n"),
       "inf.stl:5: 'inf' is not a finite number"},
      {"short.stl",
       std::string(80, ' ') + std::string("\x40\x42\x0f\0", 4) + std::string(100, '\0'),
       "short.stl: neither ASCII STL (no 'solid') nor binary STL (84 + 50 × N bytes; this file "
       "has N = 1000000 facets"},
  };
  const fs::path io = facet::test::scratch_dir("ply_stl_hostile.io");
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path dir = facet::test::scratch_dir("ply_stl_hostile." + c.file);
    write_file(dir / c.file, c.bytes);
    const std::set<std::string> before = listing(dir);
    const RunResult r = facet::test::run_facet(
        {"render", c.file, "-o", "out.png", "--size", "64x48"}, dir.string(), io.string());
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_TRUE(!r.err.empty() && r.err.find('\n') == r.err.size() - 1)
        << "stderr must be one line: " << describe(r);
    EXPECT_EQ(r.err.rfind("error: " + c.error, 0), 0u) << "expected: error: " << c.error << "\n"
                                                       << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(listing(dir), before) << "facet left a file behind";
  }
}

}  // namespace
