// The facet command line against SPEC §2 and §3, run as a separate process: exit codes, the
// one-line "error: FILE[:LINE]: ..." format, warnings and --strict, limits checked before any
// large allocation, no output (or temporary) left behind on failure, deterministic output, and
// the side outputs (.npy/.pfm depth and linear colour, bench JSON, --version, info).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_process.h"
#include "facet/facet.h"
#include "io/image_io.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

using facet::test::RunResult;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Exactly one line, newline-terminated.
bool is_one_line(const std::string& text) {
  return !text.empty() && text.back() == '\n' && text.find('\n') == text.size() - 1;
}

// "FILE[:LINE]: message" after the "warning: " or "error: " tag (SPEC §2).
bool has_located_format(const std::string& line, const std::string& tag) {
  static const std::regex located("^[^:\n]+(:[0-9]+)?: .+$");
  return starts_with(line, tag) && std::regex_match(line.substr(tag.size()), located);
}

bool is_png(const std::string& path) {
  return starts_with(read_bytes(path), "\x89PNG\r\n\x1a\n");
}

// Each test gets an empty working folder (the facet process runs there, so errors name the
// relative paths the test passed) and a second folder for the captured stdout/stderr, so
// that the working folder's listing shows exactly what facet created.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name =
        std::string("cli.") + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = facet::test::scratch_dir(name);
    io_dir_ = facet::test::scratch_dir(name + ".io");
  }

  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  void write(const std::string& name, const std::string& text) { write_bytes(path(name), text); }

  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_))
      names.insert(entry.path().filename().string());
    return names;
  }

  // Runs facet with `args` in the working folder; stdin is /dev/null.
  RunResult run(const std::vector<std::string>& args) const {
    return facet::test::run_facet(args, dir_, io_dir_);
  }

  static std::string describe(const std::vector<std::string>& args, const RunResult& r) {
    std::string command = "facet";
    for (const std::string& a : args) command += " " + a;
    return "command: " + command + "\nexit code: " + std::to_string(r.exit_code) + "\nstdout: [" +
           r.out.substr(0, 2000) + "]\nstderr: [" + r.err.substr(0, 2000) + "]";
  }

  // Bad input: exit 2, stderr exactly one line starting with `prefix` ("error: FILE[:LINE]: "
  // or just "error: "), nothing on stdout, and no file created in the working folder (neither
  // the output nor a temporary).
  RunResult expect_input_error(const std::vector<std::string>& args, const std::string& prefix) {
    std::set<std::string> before = listing();
    RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << describe(args, r);
    EXPECT_TRUE(is_one_line(r.err)) << "stderr must be exactly one line\n" << describe(args, r);
    EXPECT_TRUE(starts_with(r.err, prefix)) << "expected prefix: " << prefix << "\n"
                                            << describe(args, r);
    EXPECT_EQ(r.out, "") << describe(args, r);
    EXPECT_EQ(listing(), before) << "facet left files behind\n" << describe(args, r);
    return r;
  }

  // A problem that still allows a picture: exit 0, the PNG written and nothing else created,
  // every stderr line a located warning, one of them starting with `warning_prefix` and
  // mentioning `mention`. Then the same with --strict: exit 2, one error line at the same place,
  // no output.
  void expect_warning(const std::string& input, const std::vector<std::string>& extra,
                      const std::string& warning_prefix, const std::string& mention) {
    std::vector<std::string> args = {"render", input, "-o", "out.png", "--size", "32x24"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::set<std::string> expected = listing();
    expected.insert("out.png");
    RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 0) << describe(args, r);
    EXPECT_TRUE(is_png(path("out.png"))) << describe(args, r);
    EXPECT_EQ(listing(), expected) << describe(args, r);
    bool found = false;
    for (const std::string& line : lines_of(r.err)) {
      EXPECT_TRUE(has_located_format(line, "warning: ")) << "not a warning line: " << line;
      found =
          found || (starts_with(line, warning_prefix) && line.find(mention) != std::string::npos);
    }
    EXPECT_TRUE(found) << "expected a warning starting " << warning_prefix << " mentioning "
                       << mention << "\n"
                       << describe(args, r);

    args[3] = "strict.png";
    args.push_back("--strict");
    std::string error_prefix = "error: " + warning_prefix.substr(std::strlen("warning: "));
    RunResult s = expect_input_error(args, error_prefix);
    EXPECT_NE(s.err.find(mention), std::string::npos) << describe(args, s);
  }

  std::string dir_, io_dir_;
};

// Three vertices and a triangle; `face` replaces the "f" line.
std::string triangle_obj(const std::string& face = "f 1 2 3") {
  return "v 0 0 0\nv 1 0 0\nv 0 1 0\n" + face + "\n";
}

// A scene of one textured cube; map_kd is on line 6.
std::string textured_scene(const std::string& map_kd) {
  return "{\n"
         "  \"image\": {\"width\": 32, \"height\": 24},\n"
         "  \"objects\": [\n"
         "    {\"primitive\": \"cube\",\n"
         "     \"rotate\": [30, 40, 0],\n"
         "     \"material\": {\"map_kd\": \"" +
         map_kd +
         "\"}}\n"
         "  ]\n"
         "}\n";
}

// ---- Bad input: exit 2, one error line, nothing written -------------------------------------

TEST_F(CliTest, ObjVertexIndexOutOfRangeNamesFileAndLine) {
  write("tri.obj", "# a triangle\n" + triangle_obj("f 1 2 4"));
  expect_input_error({"render", "tri.obj", "-o", "out.png"}, "error: tri.obj:5: ");
}

TEST_F(CliTest, ObjNonNumericCoordinateNamesFileAndLine) {
  write("tri.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n");
  expect_input_error({"render", "tri.obj", "-o", "out.png"}, "error: tri.obj:2: ");
}

TEST_F(CliTest, ObjNanCoordinateNamesFileAndLine) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n");
  expect_input_error({"render", "tri.obj", "-o", "out.png"}, "error: tri.obj:3: ");
}

TEST_F(CliTest, SceneUnknownKeyNamesItsLine) {
  write("scene.json",
        "{\n"
        "  \"camera\": {\"fov_y\": 60},\n"
        "  \"image\": {\"width\": 32, \"height\": 24},\n"
        "  \"lihgts\": []\n"
        "}\n");
  expect_input_error({"render", "scene.json", "-o", "out.png"},
                     "error: scene.json:4: unknown key \"lihgts\"");
}

TEST_F(CliTest, SceneWrongTypeNamesItsLine) {
  write("scene.json",
        "{\n"
        "  \"camera\": {\n"
        "    \"position\": [0, 0, 5],\n"
        "    \"fov_y\": \"wide\"\n"
        "  }\n"
        "}\n");
  RunResult r =
      expect_input_error({"render", "scene.json", "-o", "out.png"}, "error: scene.json:4: ");
  EXPECT_NE(r.err.find("fov_y"), std::string::npos) << r.err;
}

TEST_F(CliTest, SceneInvalidJsonNamesItsLine) {
  write("scene.json",
        "{\n"
        "  \"camera\": {\n"
        "    \"fov_y\": 60,\n"
        "    \"near\": @\n"
        "  }\n"
        "}\n");
  expect_input_error({"render", "scene.json", "-o", "out.png"}, "error: scene.json:4: ");
}

TEST_F(CliTest, SceneImageWidthZeroAndOverLimit) {
  for (const char* width : {"0", "20000"}) {
    SCOPED_TRACE(width);
    write("scene.json", std::string("{\n  \"image\": {\n    \"height\": 10,\n    \"width\": ") +
                            width + "\n  }\n}\n");
    expect_input_error({"render", "scene.json", "-o", "out.png"}, "error: scene.json:4: ");
  }
}

TEST_F(CliTest, SizeFlagZeroAndOverLimit) {
  for (const auto& [size, side] : std::vector<std::pair<const char*, const char*>>{
           {"0x10", "width"}, {"20000x10", "width"}, {"10x0", "height"}, {"10x20000", "height"}}) {
    SCOPED_TRACE(size);
    expect_input_error({"render", "demo", "-o", "out.png", "--size", size},
                       std::string("error: \"") + side + "\" must be an integer in 1..16384\n");
  }
}

// Issue 21: numbers never wrap. A side too large for an int is out of range by name, not
// taken modulo 2^32, and a limit is a whole number of 0..2^64-1, not "-1" read as 2^64-1.
TEST_F(CliTest, NumbersThatWouldWrapAreRefused) {
  for (const char* size : {"4294967360x64", "99999999999x1", "64x99999999999999999999999"}) {
    SCOPED_TRACE(size);
    expect_input_error({"render", "demo", "-o", "out.png", "--size", size}, "error: \"");
  }
  expect_input_error({"render", "demo", "-o", "out.png", "--size", "4294967360x64"},
                     "error: \"width\" must be an integer in 1..16384\n");
  for (const char* flag :
       {"--max-triangles", "--max-texture-memory", "--max-memory", "--max-file-size"}) {
    for (const char* value : {"-1", "-5", "18446744073709551617", "1e9", "12abc"}) {
      SCOPED_TRACE(std::string(flag) + " " + value);
      expect_input_error({"render", "demo", "-o", "out.png", "--size", "8x8", flag, value},
                         std::string("error: ") + flag + ": must be a whole number in 0..");
    }
  }
  // The largest value is a value.
  const auto r = run({"render", "demo", "-o", "out.png", "--size", "8x8", "--max-triangles",
                      "18446744073709551615"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// Issue 21: an output path that is a folder is refused with the real cause, the folder kept.
TEST_F(CliTest, OutputOntoAFolderSaysWhy) {
  fs::create_directory(fs::path(dir_) / "out.png");
  const auto r = run({"render", "demo", "-o", "out.png", "--size", "8x8"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("out.png: cannot write (Is a directory)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Success"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_directory(fs::path(dir_) / "out.png"));
}

// Issue 15: an option out of range is one message, from a flag as from a scene file, where it
// also names the file and line.
TEST_F(CliTest, OutOfRangeFlagAndSceneKeySayTheSame) {
  struct Case {
    const char *flag, *key, *value, *expected;
  };
  for (const Case& c :
       std::vector<Case>{{"--anisotropy", "anisotropy", "17", "an integer in 1..16"},
                         {"--shadow-map-size", "shadow_map_size", "8", "an integer in 16..16384"},
                         {"--threads", "threads", "2000", "an integer in 0..1024"},
                         {"--exposure", "exposure", "-1", "finite and >= 0"},
                         {"--msaa", "msaa", "3", "1, 2, 4 or 8"},
                         {"--fov", "fov_y", "180", "in (0, 180)"}}) {
    SCOPED_TRACE(c.key);
    const std::string message = std::string("\"") + c.key + "\" must be " + c.expected + "\n";
    // A camera value is named by the flag that gave it (SPEC §2's degenerate cameras).
    const bool camera = std::string(c.key) == "fov_y";
    expect_input_error(
        {"render", "demo", "-o", "out.png", "--size", "8x8", c.flag, c.value},
        "error: " + (camera ? std::string(c.flag) + " must be " + c.expected + "\n" : message));
    const std::string block = camera ? "camera" : "render";
    write("scene.json",
          "{\n  \"" + block + "\": {\n    \"" + c.key + "\": " + c.value + "\n  }\n}\n");
    expect_input_error({"render", "scene.json", "-o", "out.png"},
                       "error: scene.json:3: " + message);
  }
}

TEST_F(CliTest, MaxImageSizeFlagLowersTheLimit) {
  write("tri.obj", triangle_obj());
  expect_input_error(
      {"render", "tri.obj", "-o", "out.png", "--size", "64x48", "--max-image-size", "32"},
      "error: ");
}

// The limit flags bind the built-in demo scene as they bind a loaded file.
TEST_F(CliTest, LimitFlagsApplyToTheDemoScene) {
  expect_input_error(
      {"render", "demo", "-o", "out.png", "--size", "64x48", "--max-image-size", "32"}, "error: ");
  expect_input_error({"render", "demo", "-o", "out.png", "--size", "8x8", "--msaa", "8", "--ssaa",
                      "2", "--max-samples", "16"},
                     "error: ");
  expect_input_error({"render", "demo", "-o", "out.png", "--size", "8x8", "--max-triangles", "10"},
                     "error: ");
}

TEST_F(CliTest, FaceCountOverLimitIsRefusedBeforeAnyTriangleIsBuilt) {
  // 10^7 degenerate faces over one vertex: 80 MB that the pre-scan must refuse at the first face
  // over the default limit of 8M, before any per-triangle memory. Bounded by work, not time: the
  // peak memory, over that of the same refusal of a 13-face file, stays under the file's own
  // bytes (read whole) and 32 MiB. Parsing the 8M triangles first would add 12 bytes of corner
  // indices and more per triangle, hundreds of MB, on any machine and in any build.
  constexpr uint64_t kFileBytes = 8 + 10'000'000ull * 8;
  {
    std::string block;
    for (int i = 0; i < 100'000; ++i) block += "f 1 1 1\n";
    std::ofstream out(path("huge.obj"), std::ios::binary);
    out << "v 0 0 0\n";
    for (int i = 0; i < 100; ++i) out << block;
    ASSERT_TRUE(out.good());
  }
  std::string small = "v 0 0 0\n";
  for (int i = 0; i < 13; ++i) small += "f 1 1 1\n";
  write("small.obj", small);
  const RunResult baseline = expect_input_error(
      {"render", "small.obj", "-o", "out.png", "--max-triangles", "12"}, "error: small.obj:14: ");
  RunResult r =
      expect_input_error({"render", "huge.obj", "-o", "out.png"}, "error: huge.obj:8000002: ");
  EXPECT_NE(r.err.find("triangle"), std::string::npos) << r.err;
  const double extra_mib = double(r.max_rss_kb - baseline.max_rss_kb) / 1024;
  std::printf("peak memory %.1f MiB over the 13-face refusal, for a %.1f MiB file\n", extra_mib,
              double(kFileBytes) / (1 << 20));
  EXPECT_LT(extra_mib, double(kFileBytes) / (1 << 20) + 32);
  fs::remove(path("huge.obj"));
}

TEST_F(CliTest, MaxTrianglesFlagRejectsASmallFile) {
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
  for (int i = 0; i < 12; ++i) obj += i % 2 ? "f 1 2 3\n" : "f 2 4 3\n";
  write("small.obj", obj);
  expect_input_error({"render", "small.obj", "-o", "out.png", "--max-triangles", "10"},
                     "error: small.obj:");
  // Within the limit it renders.
  RunResult r =
      run({"render", "small.obj", "-o", "out.png", "--size", "16x16", "--max-triangles", "12"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(CliTest, MissingInputFile) {
  expect_input_error({"render", "missing.obj", "-o", "out.png"}, "error: missing.obj");
  expect_input_error({"render", "missing.json", "-o", "out.png"}, "error: missing.json");
  expect_input_error({"info", "missing.obj"}, "error: missing.obj");
}

TEST_F(CliTest, MissingMeshInsideASceneNamesTheMesh) {
  write("scene.json", "{\"objects\": [{\"mesh\": \"models/gone.obj\"}]}\n");
  RunResult r = expect_input_error({"render", "scene.json", "-o", "out.png"}, "error: ");
  EXPECT_NE(r.err.find("gone.obj"), std::string::npos) << r.err;
}

TEST_F(CliTest, UnknownFlag) {
  expect_input_error({"render", "demo", "-o", "out.png", "--no-such-flag"}, "error: ");
  expect_input_error({"--no-such-flag"}, "error: ");
  expect_input_error({"bench", "demo", "--frames", "1", "--bogus", "3"}, "error: ");
}

TEST_F(CliTest, MissingRequiredOutput) {
  expect_input_error({"render", "demo"}, "error: ");
}

TEST_F(CliTest, UnknownOutputExtension) {
  expect_input_error({"render", "demo", "-o", "out.bmp"}, "error: out.bmp");
  expect_input_error({"render", "demo", "-o", "out"}, "error: out");
  // A bad side output is found before anything is written, the PNG included.
  expect_input_error({"render", "demo", "-o", "out.png", "--depth", "d.exr"}, "error: d.exr");
  expect_input_error({"render", "demo", "-o", "out.png", "--linear", "l.tiff"}, "error: l.tiff");
}

TEST_F(CliTest, Msaa3IsRejected) {
  RunResult r = expect_input_error(
      {"render", "demo", "-o", "out.png", "--size", "8x8", "--msaa", "3"}, "error: ");
  EXPECT_NE(r.err.find("msaa"), std::string::npos) << r.err;
  write("scene.json", "{\n  \"render\": {\n    \"msaa\": 3\n  }\n}\n");
  expect_input_error({"render", "scene.json", "-o", "out.png"}, "error: scene.json:3: ");
}

TEST_F(CliTest, UnwritableOutputIsExitCodeOne) {
  // Not bad input: an I/O failure (SPEC §2 exit code 1), still one error line.
  RunResult r = run({"render", "demo", "-o", "no/such/folder/out.png", "--size", "8x8"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(is_one_line(r.err) && starts_with(r.err, "error: ")) << r.err;
}

// ---- Warnings: exit 0 with a picture; --strict makes them errors --------------------------

TEST_F(CliTest, MissingTextureWarns) {
  write("scene.json", textured_scene("nothere.png"));
  expect_warning("scene.json", {}, "warning: ", "nothere.png");
}

TEST_F(CliTest, TruncatedTgaTextureWarns) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  std::string tga = read_bytes(facet::test::shared_path("assets/tinyrenderer_floor_grid/grid.tga"));
  ASSERT_GT(tga.size(), 10'000u);
  write("grid.tga", tga.substr(0, 5000));
  write("scene.json", textured_scene("grid.tga"));
  expect_warning("scene.json", {}, "warning: ", "grid.tga");
}

TEST_F(CliTest, TruncatedPngTextureWarns) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  std::string png = read_bytes(facet::test::shared_path("assets/spot/spot_texture.png"));
  ASSERT_GT(png.size(), 10'000u);
  write("spot.png", png.substr(0, png.size() / 2));
  write("scene.json", textured_scene("spot.png"));
  expect_warning("scene.json", {}, "warning: ", "spot.png");
}

// Finds the first IDAT chunk of a PNG: offset of its data and its length.
bool find_idat(const std::string& png, size_t& data_offset, uint32_t& length) {
  size_t p = 8;
  while (p + 12 <= png.size()) {
    auto byte = [&](size_t i) { return uint32_t(uint8_t(png[i])); };
    length = byte(p) << 24 | byte(p + 1) << 16 | byte(p + 2) << 8 | byte(p + 3);
    if (png.compare(p + 4, 4, "IDAT") == 0) {
      data_offset = p + 8;
      return data_offset + length + 4 <= png.size();
    }
    p += 12 + size_t(length);
  }
  return false;
}

TEST_F(CliTest, CorruptPngTextureWarns) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  std::string png = read_bytes(facet::test::shared_path("assets/spot/spot_texture.png"));
  size_t offset = 0;
  uint32_t length = 0;
  ASSERT_TRUE(find_idat(png, offset, length));
  // One flipped byte inside the compressed data: the chunk's CRC no longer matches.
  std::string data_flipped = png;
  data_flipped[offset + length / 2] ^= 0x55;
  write("spot.png", data_flipped);
  write("scene.json", textured_scene("spot.png"));
  expect_warning("scene.json", {}, "warning: ", "spot.png");
}

TEST_F(CliTest, PngWithBadIdatCrcWarns) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  std::string png = read_bytes(facet::test::shared_path("assets/spot/spot_texture.png"));
  size_t offset = 0;
  uint32_t length = 0;
  ASSERT_TRUE(find_idat(png, offset, length));
  // The data intact, only the stored CRC wrong: detectable by the CRC alone.
  std::string crc_flipped = png;
  crc_flipped[offset + length] ^= 0x01;
  write("spot.png", crc_flipped);
  write("scene.json", textured_scene("spot.png"));
  expect_warning("scene.json", {}, "warning: ", "spot.png");
}

TEST_F(CliTest, ObjNormalIndexOutOfRangeWarns) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n# face\nf 1//1 2//5 3//1\n");
  expect_warning("tri.obj", {}, "warning: tri.obj:6: ", "normal");
}

TEST_F(CliTest, ObjUvIndexOutOfRangeWarns) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/9 3/1\n");
  expect_warning("tri.obj", {}, "warning: tri.obj:5: ", "uv");
}

TEST_F(CliTest, MissingMtlWarns) {
  write("tri.obj", "# no library here\nmtllib missing.mtl\n" + triangle_obj());
  expect_warning("tri.obj", {}, "warning: tri.obj:2: ", "missing.mtl");
}

TEST_F(CliTest, InfoListsWarnings) {
  write("tri.obj", "mtllib missing.mtl\n" + triangle_obj());
  RunResult r = run({"info", "tri.obj"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("missing.mtl"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("triangles: 1"), std::string::npos) << r.out;
  expect_input_error({"info", "tri.obj", "--strict"}, "error: tri.obj:1: ");
}

// ---- Determinism ---------------------------------------------------------------------------

TEST_F(CliTest, RendersAreByteIdentical) {
  RunResult a = run({"render", "demo", "-o", "a.png"});
  RunResult b = run({"render", "demo", "-o", "b.png"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  std::string a_bytes = read_bytes(path("a.png"));
  EXPECT_TRUE(is_png(path("a.png")));
  EXPECT_TRUE(a_bytes == read_bytes(path("b.png"))) << "two runs gave different files";
  EXPECT_EQ(listing(), (std::set<std::string>{"a.png", "b.png"}));
}

// --png-level trades time for size only (issue 20): every level decodes to the default's
// pixels, a higher level never gives a larger file here, and anything but 0..9 is refused.
TEST_F(CliTest, PngLevelChangesTheFileNotThePicture) {
  std::vector<std::string> names;
  for (const char* level : {"0", "1", "6", "9"}) {
    names.push_back(std::string("level") + level + ".png");
    const RunResult r = run({"render", "demo", "-o", names.back(), "--png-level", level});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const RunResult plain = run({"render", "demo", "-o", "default.png"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_TRUE(read_bytes(path("default.png")) == read_bytes(path("level1.png")))
      << "the default is level 1";
  const facet::Image8 expected = facet::load_image(path("default.png"), facet::Limits{});
  uintmax_t previous = UINTMAX_MAX;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(facet::load_image(path(name), facet::Limits{}).pixels == expected.pixels);
    const uintmax_t size = std::filesystem::file_size(path(name));
    EXPECT_LE(size, previous);
    previous = size;
  }
  EXPECT_GT(std::filesystem::file_size(path("level0.png")),
            3 * std::filesystem::file_size(path("level1.png")));  // 0 stores, 1 compresses
  for (const char* bad : {"10", "-1", "1e1", "x", ""}) {
    SCOPED_TRACE(bad);
    expect_input_error({"render", "demo", "-o", "bad.png", "--png-level", bad},
                       "error: --png-level: must be a whole number in 0..9");
  }
}

TEST_F(CliTest, ThreadCountDoesNotChangeTheImage) {
  RunResult one = run({"render", "demo", "-o", "t1.png", "--threads", "1"});
  RunResult two = run({"render", "demo", "-o", "t2.png", "--threads", "2"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_TRUE(read_bytes(path("t1.png")) == read_bytes(path("t2.png")))
      << "--threads 1 and --threads 2 differ";
}

// ---- Side outputs ----------------------------------------------------------------------------

// A parsed .npy (version 1.0, '<f4', C order) or .pfm file.
struct FloatImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // rows top first, whichever the file's order
};

FloatImage read_npy(const std::string& path) {
  FloatImage image;
  std::string bytes = read_bytes(path);
  EXPECT_GE(bytes.size(), 10u);
  if (bytes.size() < 10) return image;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  size_t header_length = uint8_t(bytes[8]) | size_t(uint8_t(bytes[9])) << 8;
  size_t data_offset = 10 + header_length;
  EXPECT_EQ(data_offset % 64, 0u) << "npy header must pad the data to 64 bytes";
  std::string header = bytes.substr(10, header_length);
  EXPECT_TRUE(!header.empty() && header.back() == '\n') << header;
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos) << header;
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos) << header;
  int h = 0, w = 0, c = 0;
  size_t shape = header.find("'shape': (");
  EXPECT_NE(shape, std::string::npos) << header;
  if (shape == std::string::npos) return image;
  const char* s = header.c_str() + shape + std::strlen("'shape': (");
  if (std::sscanf(s, "%d, %d, %d)", &h, &w, &c) == 3) {
    image.channels = c;
  } else if (std::sscanf(s, "%d, %d)", &h, &w) == 2) {
    image.channels = 1;
  } else {
    ADD_FAILURE() << "bad shape in " << header;
    return image;
  }
  image.width = w;
  image.height = h;
  size_t count = size_t(w) * h * image.channels;
  EXPECT_EQ(bytes.size(), data_offset + count * 4) << path;
  if (bytes.size() != data_offset + count * 4) return image;
  image.pixels.resize(count);
  std::memcpy(image.pixels.data(), bytes.data() + data_offset, count * 4);
  return image;
}

FloatImage read_pfm(const std::string& path) {
  FloatImage image;
  std::string bytes = read_bytes(path);
  // "PF" (RGB) or "Pf" (grey), then width height, then the scale (negative = little-endian),
  // each ended by one whitespace character.
  char kind[3] = {};
  int w = 0, h = 0, consumed = 0;
  float scale = 0;
  if (std::sscanf(bytes.c_str(), "%2s %d %d %f%n", kind, &w, &h, &scale, &consumed) != 4) {
    ADD_FAILURE() << "bad PFM header in " << path;
    return image;
  }
  EXPECT_LT(scale, 0.0f) << "facet writes little-endian PFM";
  image.channels = std::string(kind) == "PF" ? 3 : std::string(kind) == "Pf" ? 1 : 0;
  EXPECT_NE(image.channels, 0) << kind;
  image.width = w;
  image.height = h;
  size_t data_offset = size_t(consumed) + 1;
  size_t count = size_t(w) * h * image.channels;
  EXPECT_EQ(bytes.size(), data_offset + count * 4) << path;
  if (bytes.size() != data_offset + count * 4 || image.channels == 0) return image;
  image.pixels.resize(count);
  // Rows bottom first in the file; flip to top first.
  size_t row = size_t(w) * image.channels;
  for (int y = 0; y < h; ++y)
    std::memcpy(&image.pixels[size_t(h - 1 - y) * row], bytes.data() + data_offset + y * row * 4,
                row * 4);
  return image;
}

TEST_F(CliTest, DepthAndLinearOutputs) {
  RunResult r = run({"render", "demo", "-o", "a.png", "--size", "64x48", "--depth", "d.npy",
                     "--linear", "l.pfm"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  RunResult s = run({"render", "demo", "-o", "b.png", "--size", "64x48", "--depth", "d.pfm",
                     "--linear", "l.npy"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(listing(),
            (std::set<std::string>{"a.png", "b.png", "d.npy", "d.pfm", "l.npy", "l.pfm"}));

  FloatImage depth_npy = read_npy(path("d.npy")), depth_pfm = read_pfm(path("d.pfm"));
  FloatImage linear_npy = read_npy(path("l.npy")), linear_pfm = read_pfm(path("l.pfm"));
  for (const FloatImage* image : {&depth_npy, &depth_pfm, &linear_npy, &linear_pfm}) {
    EXPECT_EQ(image->width, 64);
    EXPECT_EQ(image->height, 48);
  }
  EXPECT_EQ(depth_npy.channels, 1);
  EXPECT_EQ(depth_pfm.channels, 1);
  EXPECT_EQ(linear_npy.channels, 3);
  EXPECT_EQ(linear_pfm.channels, 3);

  // Same frame both times, so the two orders must agree once the PFM's rows are flipped.
  EXPECT_TRUE(depth_npy.pixels == depth_pfm.pixels) << ".npy top first vs .pfm bottom first";
  EXPECT_TRUE(linear_npy.pixels == linear_pfm.pixels) << ".npy top first vs .pfm bottom first";
  int out_of_range = 0;
  for (float d : depth_npy.pixels) out_of_range += !(d >= 0.0f && d <= 1.0f);
  EXPECT_EQ(out_of_range, 0) << "window depth must lie in [0, 1]";
  int bad_linear = 0;
  for (float c : linear_npy.pixels) bad_linear += !(std::isfinite(c) && c >= 0.0f);
  EXPECT_EQ(bad_linear, 0) << "linear colour must be finite and non-negative";
}

TEST_F(CliTest, StatsPrintsOneJsonObject) {
  RunResult r = run({"render", "demo", "-o", "a.png", "--size", "32x24", "--stats"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(is_one_line(r.out)) << r.out;
  nlohmann::json stats = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(stats.is_object()) << r.out;
}

TEST_F(CliTest, BenchPrintsOneJsonObject) {
  std::vector<std::string> args = {"bench",    "demo", "--frames", "3",
                                   "--warmup", "1",    "--size",   "160x90"};
  RunResult r = run(args);
  ASSERT_EQ(r.exit_code, 0) << describe(args, r);
  ASSERT_TRUE(is_one_line(r.out)) << "stdout must be one JSON object on one line\n"
                                  << describe(args, r);
  nlohmann::json bench = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(bench.is_object()) << r.out;
  for (const char* key :
       {"frames", "width", "height", "triangles", "threads", "median_ms", "min_ms"}) {
    ASSERT_TRUE(bench.contains(key) && bench[key].is_number()) << key << " in " << r.out;
  }
  EXPECT_EQ(bench["frames"], 3);
  EXPECT_EQ(bench["width"], 160);
  EXPECT_EQ(bench["height"], 90);
  EXPECT_GT(bench["triangles"].get<double>(), 0);
  EXPECT_GE(bench["threads"].get<double>(), 1);
  EXPECT_GE(bench["min_ms"].get<double>(), 0);
  EXPECT_LE(bench["min_ms"].get<double>(), bench["median_ms"].get<double>());
  ASSERT_TRUE(bench.contains("stages_median_ms") && bench["stages_median_ms"].is_object()) << r.out;
  const nlohmann::json& stages = bench["stages_median_ms"];
  for (const char* stage : {"vertex", "setup", "bin", "raster", "shade", "resolve", "shadow"}) {
    ASSERT_TRUE(stages.contains(stage) && stages[stage].is_number()) << stage << " in " << r.out;
    EXPECT_GE(stages[stage].get<double>(), 0) << stage;
  }
  // Nothing but the JSON: no image written.
  EXPECT_TRUE(listing().empty());
}

TEST_F(CliTest, BenchTimesFramesWithOutputsAndRefusesUnknownOnes) {
  const std::vector<std::string> args = {"bench",  "demo",  "--frames", "1",     "--size",
                                         "160x90", "--aov", "depth",    "--aov", "object_id"};
  RunResult r = run(args);
  ASSERT_EQ(r.exit_code, 0) << describe(args, r);
  ASSERT_TRUE(nlohmann::json::parse(r.out, nullptr, false).is_object()) << r.out;
  RunResult bad =
      expect_input_error({"bench", "demo", "--frames", "1", "--aov", "masks"}, "error: ");
  EXPECT_NE(bad.err.find("--aov"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("masks"), std::string::npos) << bad.err;
  EXPECT_TRUE(listing().empty());
}

TEST_F(CliTest, BenchRejectsZeroFrames) {
  expect_input_error({"bench", "demo", "--frames", "0", "--size", "8x8"}, "error: ");
}

// SPEC §10 (issue 20's whole-process time): render, info and bench load no window-system or
// audio library; SDL2 and what it pulls in (about 45 libraries) are a module that `facet view`
// alone opens (the viewer tests open it). LD_DEBUG=libs has the dynamic loader name every
// library it initialises, the ones opened later included; libspng shows that it does.
TEST_F(CliTest, RenderLoadsNoWindowSystemLibrary) {
  facet::test::RunOptions options;
  options.environment = {"LD_DEBUG=libs"};
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"render", "demo", "-o", "x.png", "--size", "64x48"},
           {"info", "demo"},
           {"bench", "demo", "--frames", "1", "--warmup", "0", "--size", "64x48"}}) {
    SCOPED_TRACE(args[0]);
    const RunResult r = facet::test::run_facet(args, dir_, io_dir_, options);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("calling init: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("libspng"), std::string::npos) << r.err;
    for (const char* library : {"libSDL2", "libX11", "libxcb", "libwayland", "libdecor",
                                "libasound", "libpulse", "libdbus", "libfacet_sdl"})
      EXPECT_EQ(r.err.find(library), std::string::npos) << args[0] << " loaded " << library;
  }
}

TEST_F(CliTest, VersionMentionsTheVersion) {
  RunResult r = run({"--version"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(facet::version()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(facet::build_type()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CUDA"), std::string::npos) << r.out;
}

// Issue 8: without a usable GPU (this machine, CI), --backend cuda is a clear error, not a crash
// or a CPU render in disguise; where a GPU is usable the cuda.* golden tests judge the backend.
TEST_F(CliTest, BackendCudaWithoutGpuIsAnInputError) {
  const RunResult version = run({"--version"});
  if (version.out.find("CUDA backend: compiled in; GPU") != std::string::npos)
    GTEST_SKIP() << "a GPU is usable here: " << version.out;
  for (const char* command : {"render", "bench"}) {
    std::vector<std::string> args = {command, "demo", "--size", "16x16", "--backend", "cuda"};
    if (std::string(command) == "render") args.insert(args.begin() + 2, {"-o", "out.png"});
    const RunResult r = expect_input_error(args, "error: --backend cuda: ");
    EXPECT_TRUE(r.err.find("not compiled") != std::string::npos ||
                r.err.find("no usable GPU") != std::string::npos)
        << r.err;
  }
}

TEST_F(CliTest, HelpExitsZero) {
  RunResult r = run({"render", "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // SPEC §2: every limit is settable by a flag listed in --help.
  for (const char* flag : {"--size", "--msaa", "--strict", "--depth", "--linear", "--max-triangles",
                           "--max-file-size", "--max-texture-size", "--max-image-size"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag << " missing from render --help";
  for (const char* sub : {"bench", "info"}) {
    RunResult h = run({sub, "--help"});
    EXPECT_EQ(h.exit_code, 0) << sub << ": " << h.err;
    EXPECT_FALSE(h.out.empty()) << sub;
  }
}

TEST_F(CliTest, InfoDemo) {
  RunResult r = run({"info", "demo"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("triangles:"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

}  // namespace

// ---- Issue 16: cameras and pictures that are probably wrong -----------------------------------

// Acceptance 3: each degenerate camera is one error line naming the flag, or the scene file and
// line, in render and in bench; a top-down camera with the default up renders with a warning.
TEST_F(CliTest, DegenerateCamerasAreRefusedWhereTheyCameFrom) {
  write("tri.obj", triangle_obj());
  const std::vector<std::pair<std::vector<std::string>, std::string>> flags = {
      {{"--camera-pos", "1,2,3", "--look-at", "1,2,3"},
       "error: --camera-pos and --look-at are the same point: the camera looks nowhere\n"},
      {{"--up", "0,0,0"}, "error: --up must not be zero\n"},
      {{"--look-at", "nan,0,0"}, "error: --look-at must be finite\n"},
      {{"--fov", "0"}, "error: --fov must be in (0, 180)\n"},
      {{"--near", "0"}, "error: --near must be finite and > 0\n"},
      {{"--near", "5", "--far", "1"}, "error: --far must be greater than --near\n"},
      {{"--ortho", "-1"}, "error: --ortho must be finite and > 0\n"},
      {{"--distance", "0"}, "error: --distance must be finite and > 0\n"},
      {{"--azimuth", "30", "--camera-pos", "0,0,4"}, "error: --azimuth, --elevation and"},
  };
  for (const auto& [extra, message] : flags) {
    for (const char* command : {"render", "bench"}) {
      std::vector<std::string> args = {command, "tri.obj", "--size", "16x16"};
      if (std::string(command) == "render") args.insert(args.end(), {"-o", "out.png"});
      args.insert(args.end(), extra.begin(), extra.end());
      const RunResult r = expect_input_error(args, message);
    }
  }
  const std::vector<std::pair<std::string, std::string>> scenes = {
      {"{\n  \"camera\": {\"position\": [1, 2, 3],\n             \"look_at\": [1, 2, 3]}\n}\n",
       "error: scene.json:2: \"position\" and \"look_at\" are the same point"},
      {"{\n\n  \"camera\": {\"up\": [0, 0, 0]}\n}\n",
       "error: scene.json:3: \"up\" must not be zero"},
      {"{\n  \"camera\": {\"near\": 2, \"far\": 1}\n}\n",
       "error: scene.json:2: \"far\" must be greater than \"near\""},
      {"{\n  \"camera\": {\"projection\": \"orthographic\", \"ortho_height\": 0}\n}\n",
       "error: scene.json:2: \"ortho_height\" must be finite and > 0"},
  };
  for (const auto& [json, message] : scenes) {
    write("scene.json", json);
    expect_input_error({"render", "scene.json", "-o", "out.png"}, message);
  }
  expect_warning("tri.obj", {"--camera-pos", "0,5,0", "--look-at", "0,0,0"},
                 "warning: tri.obj: \"up\" (0, 1, 0) is parallel",
                 "to the view direction; using (0, 0, -1)");
  write("top.json",
        "{\n  \"ambient\": [1, 1, 1],\n  \"camera\": {\"position\": [0, 5, 0]},\n"
        "  \"objects\": [{\"primitive\": \"cube\"}]\n}\n");
  expect_warning("top.json", {}, "warning: top.json:3: \"up\" (0, 1, 0) is parallel", "(0, 0, -1)");
}

// Acceptance 4: each empty result has its warning, and --strict refuses it; a bare model with no
// faces is an error.
TEST_F(CliTest, EmptyResultsAreWarnedAndStrictRefusesThem) {
  write("empty.obj", "");
  write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  for (const char* model : {"empty.obj", "points.obj"})
    expect_input_error({"render", model, "-o", "out.png"},
                       std::string("error: ") + model + ": the model has no faces");
  write("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 1\n");
  write("point.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\nf 3 2 1\n");
  expect_warning("degenerate.obj", {}, "warning: degenerate.obj: no triangle is visible",
                 "all 2 triangles are culled");
  expect_warning("point.obj", {}, "warning: point.obj: no triangle is visible",
                 "all 2 triangles are culled");
  write("scale0.json",
        "{\"ambient\": [1, 1, 1], \"objects\": [{\"primitive\": \"cube\", \"scale\": 0}]}");
  expect_warning("scale0.json", {}, "warning: scale0.json: no triangle is visible", "culled");
  write("back.obj", "v 0 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\n");
  write("back.json",
        "{\"ambient\": [1, 1, 1], \"camera\": {\"position\": [0.3, 0.3, 3], \"look_at\": "
        "[0.3, 0.3, 0]}, \"render\": {\"cull\": \"back\"}, \"objects\": [{\"mesh\": "
        "\"back.obj\"}]}");
  expect_warning("back.json", {}, "warning: back.json: no triangle is visible", "(cull: back)");
  // An edge-on polygon: the camera in its plane.
  write("edge.obj", "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3 4\n");
  expect_warning("edge.obj", {"--camera-pos", "0,0,5", "--look-at", "0,0,0"},
                 "warning: edge.obj: no triangle is visible", "culled");
  write("dark.json", "{\"objects\": [{\"primitive\": \"cube\"}]}");
  expect_warning("dark.json", {}, "warning: dark.json: no light, ambient or emission",
                 "--light-rig studio");
  write("nothing.json", "{\"ambient\": [1, 1, 1]}");
  expect_warning("nothing.json", {}, "warning: nothing.json: nothing to draw", "no triangles");
  // A light rig lights a scene file too; the bare model without one is dark.
  write("tri.obj", triangle_obj());
  expect_warning("tri.obj", {"--light-rig", "none"}, "warning: tri.obj: no light", "black");
  const RunResult lit = run({"render", "dark.json", "-o", "lit.png", "--light-rig", "headlight",
                             "--strict", "--size", "16x16"});
  EXPECT_EQ(lit.exit_code, 0) << lit.err;
}

// Issue 21: an output that is one of the scene's own inputs is refused (the next run would
// render with what this one wrote), and so is one file named as two outputs.
TEST_F(CliTest, OutputsThatAreInputsAreRefused) {
  ASSERT_EQ(run({"render", "demo", "-o", "tex.png", "--size", "8x8"}).exit_code, 0);
  write("scene.json", textured_scene("tex.png"));
  const std::string texture = read_bytes(path("tex.png"));
  expect_input_error({"render", "scene.json", "-o", "tex.png"},
                     "error: tex.png: is one of the scene's own inputs (tex.png)");
  EXPECT_EQ(read_bytes(path("tex.png")), texture);
  expect_input_error({"render", "scene.json", "-o", "out.png", "--linear", "scene.json.npy",
                      "--depth", "./scene.json.npy"},
                     "error: scene.json.npy: named as two outputs");
  // The check compares files, not names: a hard link to the texture is caught too.
  std::filesystem::create_hard_link(path("tex.png"), path("alias.png"));
  expect_input_error({"render", "scene.json", "-o", "alias.png"},
                     "error: alias.png: is one of the scene's own inputs (tex.png)");
}

// Issue 21, item 6: the real cause, and the path as the user wrote it.
TEST_F(CliTest, MessagesNameTheRealCause) {
  // A bare model at float's end: the model is at fault, not a camera the user never set.
  write("far.obj", "v 3e38 3e38 3e38\nv -3e38 -3e38 -3e38\nv 3e38 -3e38 0\nf 1 2 3\n");
  expect_input_error({"render", "far.obj", "-o", "out.png"},
                     "error: far.obj: coordinates reach (-3e+38, -3e+38, -3e+38)..(3e+38, 3e+38, "
                     "3e+38): too large to frame");
  // A mesh named through a link to a folder and "..": followed as the file system does, not
  // folded as text (dl/../m.obj is deep/../m.obj = other/m.obj, not ./m.obj).
  std::filesystem::create_directories(path("other/deep"));
  write("other/m.obj", triangle_obj());
  std::filesystem::create_directory_symlink("other/deep", path("dl"));
  write("linked.json", "{\"ambient\": [1, 1, 1], \"objects\": [{\"mesh\": \"dl/../m.obj\"}]}");
  const RunResult linked = run({"render", "linked.json", "-o", "linked.png", "--size", "16x16"});
  EXPECT_EQ(linked.exit_code, 0) << describe({"render", "linked.json"}, linked);
  // An output name of 254 characters (a file system's limit is 255) still has a temporary.
  const std::string long_name = std::string(250, 'a') + ".png";
  const RunResult named = run({"render", "demo", "-o", long_name, "--size", "8x8"});
  EXPECT_EQ(named.exit_code, 0) << named.err;
  EXPECT_TRUE(is_png(path(long_name)));
}

// ---- Per-pixel outputs (--aov, SPEC §10) -----------------------------------------------------

namespace {

// The int32 values of an .npy of shape (H, W) written by facet ('<i4').
std::vector<int32_t> read_id_npy(const std::string& path, int& width, int& height) {
  const std::string bytes = read_bytes(path);
  const size_t header_length = uint8_t(bytes[8]) | size_t(uint8_t(bytes[9])) << 8;
  const std::string header = bytes.substr(10, header_length);
  EXPECT_NE(header.find("'descr': '<i4'"), std::string::npos) << header;
  const size_t shape = header.find("'shape': (");
  EXPECT_EQ(std::sscanf(header.c_str() + shape + 10, "%d, %d)", &height, &width), 2) << header;
  std::vector<int32_t> ids(size_t(width) * height);
  EXPECT_EQ(bytes.size(), 10 + header_length + ids.size() * 4);
  std::memcpy(ids.data(), bytes.data() + 10 + header_length, ids.size() * 4);
  return ids;
}

}  // namespace

TEST_F(CliTest, AovOutputsAreWrittenTogetherInTheirFormats) {
  // One sample per pixel, where "the nearest covered sample" of window depth and "the sample
  // nearest the centre" of the other outputs are the same sample.
  RunResult r = run({"render",  "demo",
                     "-o",      "c.png",
                     "--size",  "64x48",
                     "--msaa",  "1",
                     "--depth", "wd1.npy",
                     "--aov",   "window_depth=wd2.npy",
                     "--aov",   "depth=d.npy",
                     "--aov",   "normal=n.pfm",
                     "--aov",   "uv=uv.npy",
                     "--aov",   "object_id=o.npy",
                     "--aov",   "object_id=o.png",
                     "--aov",   "triangle_id=t.npy",
                     "--aov",   "material_id=m.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // --depth and --aov window_depth are one output.
  EXPECT_EQ(read_bytes(path("wd1.npy")), read_bytes(path("wd2.npy")));
  const FloatImage depth = read_npy(path("d.npy")), window = read_npy(path("wd1.npy"));
  const FloatImage normal = read_pfm(path("n.pfm")), uv = read_npy(path("uv.npy"));
  EXPECT_EQ(normal.channels, 3);
  EXPECT_EQ(uv.channels, 2);
  int width = 0, height = 0;
  const std::vector<int32_t> objects = read_id_npy(path("o.npy"), width, height);
  ASSERT_EQ(width, 64);
  ASSERT_EQ(height, 48);
  // Where the window depth says nothing is drawn, every output says so too; elsewhere the depth
  // is a distance in front of the camera and the normal a unit vector.
  int covered = 0;
  std::set<int32_t> seen;
  for (size_t p = 0; p < objects.size(); ++p) {
    const bool nothing = window.pixels[p] == 1.0f;
    EXPECT_EQ(nothing, objects[p] == -1) << p;
    EXPECT_EQ(nothing, std::isinf(depth.pixels[p])) << p;
    if (nothing) continue;
    ++covered;
    seen.insert(objects[p]);
    EXPECT_GT(depth.pixels[p], 0.1f);
    const float* n = &normal.pixels[p * 3];
    EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0f, 1e-4f);
  }
  EXPECT_GT(covered, 1000);
  EXPECT_GE(seen.size(), 3u);  // the floor and some of the objects
  // The 16-bit PNG of ids: grey, 16 bits per sample (IHDR at byte 16).
  const std::string png = read_bytes(path("o.png"));
  ASSERT_GT(png.size(), 26u);
  EXPECT_EQ(uint8_t(png[24]), 16);  // bit depth
  EXPECT_EQ(uint8_t(png[25]), 0);   // colour type: grey
}

TEST_F(CliTest, BadAovRequestsWriteNothing) {
  for (const std::vector<std::string>& flags : {std::vector<std::string>{"--aov", "colour=x.npy"},
                                                {"--aov", "uv=x.pfm"},
                                                {"--aov", "depth"},
                                                {"--aov", "object_id=x.exr"}}) {
    std::vector<std::string> args = {"render", "demo", "-o", "c.png", "--size", "32x24"};
    args.insert(args.end(), flags.begin(), flags.end());
    RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << describe(args, r);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_TRUE(listing().empty()) << describe(args, r);
  }
}
