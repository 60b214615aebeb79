// Issue 21, acceptance 1: every loader is linear in its input. Each test grows its input until
// the loader takes 0.2 s of CPU, then gives it ten times that input: the CPU time may grow at
// most 15 times (a quadratic loader's grows a hundred). The inputs are the shapes that were
// quadratic once (a distinct material name per face, a library per material) or that stress
// the loader's per-element work, and are made outside the timing.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "io/image_io.h"
#include "io/obj_loader.h"
#include "io/ply_loader.h"
#include "io/stl_loader.h"
#include "scene/json_reader.h"
#include "scene/scene_loader.h"
#include "support/cpu_time.h"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if __has_include(<stb/stb_image_write.h>)
#include <stb/stb_image_write.h>
#else
#include <stb_image_write.h>
#endif

namespace facet {
namespace {

// Limits out of the way: what is measured is time, not refusal.
Limits unbounded() {
  Limits limits;
  limits.max_file_bytes = UINT64_MAX;
  limits.max_triangles = UINT64_MAX;
  limits.max_texture_dimension = 1 << 30;
  limits.max_texture_bytes_total = UINT64_MAX;
  return limits;
}

std::string_view view(const std::vector<uint8_t>& bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

template <typename T>
void append(std::vector<uint8_t>& out, T value) {
  const size_t at = out.size();
  out.resize(at + sizeof value);
  std::memcpy(out.data() + at, &value, sizeof value);
}

// n vertices and n triangles over them, as `v` or PLY's vertex lines.
std::string coordinates(size_t i) {
  return std::to_string(i % 1000) + " " + std::to_string(i / 1000) + " " + std::to_string(i % 7);
}

TEST(LoaderScaling, ObjIsLinearInFacesWithAMaterialNameEach) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  const std::string path = test::scratch_dir("obj_scaling") + "/m.obj";
  const test::Scaling scaling = test::measure_scaling(
      4096,
      [](size_t n) {
        std::string text;
        for (size_t i = 0; i < n + 2; ++i) text += "v " + coordinates(i) + "\n";
        for (size_t i = 1; i <= n; ++i)
          text += "usemtl m" + std::to_string(i) + "\nf " + std::to_string(i) + " " +
                  std::to_string(i + 1) + " " + std::to_string(i + 2) + "\n";
        return text;
      },
      [&](const std::string& text) {
        Diagnostics diagnostics(false);
        parse_obj(text, path, unbounded(), diagnostics);
      });
  test::expect_linear(scaling, "OBJ");
}

TEST(LoaderScaling, MtlIsLinearInMaterials) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  const std::string path = test::scratch_dir("mtl_scaling") + "/m.mtl";
  const test::Scaling scaling = test::measure_scaling(
      4096,
      [](size_t n) {
        std::string text;
        for (size_t i = 0; i < n; ++i)
          text += "newmtl m" + std::to_string(i) +
                  "\nKd 0.8 0.2 0.2\nKs 0.5 0.5 0.5\nNs 32\nmap_Kd t" + std::to_string(i) +
                  ".png\n";
        return text;
      },
      [&](const std::string& text) {
        Diagnostics diagnostics(false);
        std::vector<ObjMaterial> materials;
        MaterialNames names;
        parse_mtl(text, path, diagnostics, materials, names, UINT64_MAX);
      });
  test::expect_linear(scaling, "MTL");
}

std::string ply_header(const char* format, size_t n) {
  return std::string("ply\nformat ") + format + " 1.0\nelement vertex " + std::to_string(n + 2) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(n) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

void expect_mesh_loader_linear(const char* what, const std::string& name,
                               std::vector<uint8_t> (*make)(size_t),
                               MeshFile (*parse)(std::string_view, const std::string&,
                                                 const Limits&, Diagnostics&)) {
  const std::string path = test::scratch_dir("mesh_scaling") + "/" + name;
  const test::Scaling scaling =
      test::measure_scaling(4096, make, [&](const std::vector<uint8_t>& bytes) {
        Diagnostics diagnostics(false);
        const MeshFile model = parse(view(bytes), path, unbounded(), diagnostics);
        ASSERT_FALSE(model.corners.empty());
      });
  test::expect_linear(scaling, what);
}

TEST(LoaderScaling, AsciiPlyIsLinearInFaces) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_mesh_loader_linear(
      "ASCII PLY", "m.ply",
      [](size_t n) {
        std::string text = ply_header("ascii", n);
        for (size_t i = 0; i < n + 2; ++i) text += coordinates(i) + "\n";
        for (size_t i = 0; i < n; ++i)
          text += "3 " + std::to_string(i) + " " + std::to_string(i + 1) + " " +
                  std::to_string(i + 2) + "\n";
        return std::vector<uint8_t>(text.begin(), text.end());
      },
      parse_ply);
}

TEST(LoaderScaling, BinaryPlyIsLinearInFaces) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_mesh_loader_linear(
      "binary PLY", "m.ply",
      [](size_t n) {
        const std::string header = ply_header("binary_little_endian", n);
        std::vector<uint8_t> bytes(header.begin(), header.end());
        for (size_t i = 0; i < n + 2; ++i)
          for (float c : {float(i % 1000), float(i / 1000), float(i % 7)}) append(bytes, c);
        for (size_t i = 0; i < n; ++i) {
          append(bytes, uint8_t(3));
          for (size_t corner = 0; corner < 3; ++corner) append(bytes, int32_t(i + corner));
        }
        return bytes;
      },
      parse_ply);
}

TEST(LoaderScaling, AsciiStlIsLinearInFacets) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_mesh_loader_linear(
      "ASCII STL", "m.stl",
      [](size_t n) {
        std::string text = "solid s\n";
        for (size_t i = 0; i < n; ++i) {
          text += "facet normal 0 0 1\nouter loop\n";
          for (size_t corner = 0; corner < 3; ++corner)
            text += "vertex " + coordinates(i + corner) + "\n";
          text += "endloop\nendfacet\n";
        }
        text += "endsolid s\n";
        return std::vector<uint8_t>(text.begin(), text.end());
      },
      parse_stl);
}

TEST(LoaderScaling, BinaryStlIsLinearInFacets) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_mesh_loader_linear(
      "binary STL", "m.stl",
      [](size_t n) {
        std::vector<uint8_t> bytes(80, 0);
        append(bytes, uint32_t(n));
        for (size_t i = 0; i < n; ++i) {
          for (float c : {0.0f, 0.0f, 1.0f}) append(bytes, c);
          for (size_t corner = 0; corner < 3; ++corner)
            for (float c :
                 {float((i + corner) % 1000), float((i + corner) / 1000), float((i + corner) % 7)})
              append(bytes, c);
          append(bytes, uint16_t(0));
        }
        return bytes;
      },
      parse_stl);
}

// Images of kWidth × n rows whose content compresses like a photograph's: a gradient with a
// pattern (every decoder's work per pixel, not one long run). Wide, so that ten times the rows
// that take 0.2 s stay within the formats' bounds (TGA's 65535 rows; stb's 16384, facet's
// texture limit, for JPEG and BMP).
constexpr int kWidth = 16384;

uint8_t texel(size_t x, size_t y, int channel) {
  return uint8_t((x * 3 + y * 5 + size_t(channel) * 85 + ((x ^ y) & 31)) & 255);
}

Image8 pattern(size_t rows) {
  Image8 image;
  image.width = kWidth;
  image.height = int(rows);
  image.channels = 3;
  image.pixels.resize(size_t(kWidth) * rows * 3);
  for (size_t y = 0; y < rows; ++y)
    for (size_t x = 0; x < size_t(kWidth); ++x)
      for (int c = 0; c < 3; ++c) image.pixels[(y * kWidth + x) * 3 + c] = texel(x, y, c);
  return image;
}

using Decoder = Image8 (*)(const uint8_t*, size_t, const std::string&, const Limits&, uint64_t);

void expect_decoder_linear(const char* what, std::vector<uint8_t> (*make)(size_t), Decoder decode,
                           size_t largest_rows) {
  const test::Scaling scaling = test::measure_scaling(
      16, make,
      [&](const std::vector<uint8_t>& b) {
        const Image8 image = decode(b.data(), b.size(), what, unbounded(), UINT64_MAX);
        ASSERT_EQ(image.width, kWidth);
      },
      largest_rows / 10);
  test::expect_linear(scaling, what);
}

TEST(LoaderScaling, PngDecodeIsLinearInRows) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_decoder_linear(
      "PNG", [](size_t rows) { return encode_png("scaling.png", pattern(rows)); }, decode_png,
      SIZE_MAX);
}

// Run-length TGA: each row a run of 64 equal pixels, then 64 raw ones, across its width.
TEST(LoaderScaling, RleTgaDecodeIsLinearInRows) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_decoder_linear(
      "RLE TGA",
      [](size_t rows) {
        std::vector<uint8_t> bytes(18, 0);
        bytes[2] = 10;  // run-length true colour
        bytes[12] = uint8_t(kWidth & 255);
        bytes[13] = uint8_t(kWidth >> 8);
        bytes[14] = uint8_t(rows & 255);
        bytes[15] = uint8_t(rows >> 8);
        bytes[16] = 24;
        for (size_t y = 0; y < rows; ++y)
          for (size_t x = 0; x < size_t(kWidth); x += 128) {
            bytes.push_back(0x80 | 63);
            for (int c = 0; c < 3; ++c) bytes.push_back(texel(x, y, c));
            bytes.push_back(63);
            for (size_t i = 64; i < 128; ++i)
              for (int c = 0; c < 3; ++c) bytes.push_back(texel(x + i, y, c));
          }
        return bytes;
      },
      decode_tga, 65535);
}

// 32-bit BMP (BGRA): of stb's BMP paths the most work a pixel, so that the rows that take 0.2 s
// fit ten times under its 16384-row bound.
TEST(LoaderScaling, BmpDecodeIsLinearInRows) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_decoder_linear(
      "BMP",
      [](size_t rows) {
        const uint32_t row_bytes = kWidth * 4;
        std::vector<uint8_t> bytes = {'B', 'M'};
        append(bytes, uint32_t(54 + row_bytes * rows));
        append(bytes, uint32_t(0));
        append(bytes, uint32_t(54));
        append(bytes, uint32_t(40));
        append(bytes, int32_t(kWidth));
        append(bytes, int32_t(rows));
        append(bytes, uint16_t(1));
        append(bytes, uint16_t(32));
        for (int i = 0; i < 6; ++i) append(bytes, uint32_t(0));
        bytes.reserve(bytes.size() + size_t(row_bytes) * rows);
        for (size_t y = 0; y < rows; ++y)
          for (size_t x = 0; x < size_t(kWidth); ++x)
            for (int c = 0; c < 4; ++c) bytes.push_back(texel(x, y, c));
        return bytes;
      },
      decode_stb, 16384);
}

TEST(LoaderScaling, JpegDecodeIsLinearInRows) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  expect_decoder_linear(
      "JPEG",
      [](size_t rows) {
        const Image8 image = pattern(rows);
        std::vector<uint8_t> bytes;
        stbi_write_jpg_to_func(
            [](void* out, void* data, int size) {
              auto* vec = static_cast<std::vector<uint8_t>*>(out);
              vec->insert(vec->end(), static_cast<uint8_t*>(data),
                          static_cast<uint8_t*>(data) + size);
            },
            &bytes, image.width, image.height, 3, image.pixels.data(), 90);
        return bytes;
      },
      decode_stb, 16384);
}

// Input x10 -> CPU <= x15 (issue 21, acceptance 1), for the JSON reader and the scene loader.
TEST(LoaderScaling, JsonIsLinearInKeys) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  const test::Scaling scaling = test::measure_scaling(
      4096,
      [](size_t n) {
        std::string text = "{";
        for (size_t i = 0; i < n; ++i)
          text += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":[1,2.5,\"s\",{\"x\":null}]";
        return text + "}";
      },
      [](const std::string& text) { parse_json(text, "s.json", UINT64_MAX); });
  test::expect_linear(scaling, "JSON keys");
}

TEST(LoaderScaling, SceneIsLinearInObjects) {
  FACET_SKIP_SCALING_UNDER_SANITIZERS();
  const test::Scaling scaling = test::measure_scaling(
      1024,
      [](size_t n) {
        std::string text = "{\"objects\": [";
        for (size_t i = 0; i < n; ++i)
          text += std::string(i ? "," : "") + "{\"primitive\": \"cube\", \"translate\": [" +
                  std::to_string(i) + ", 0, 0], \"material\": {\"kd\": [1, 0, 0]}}";
        return text + "]}";
      },
      [](const std::string& text) {
        LoadOptions options;
        options.limits.max_json_values = UINT64_MAX;
        options.limits.max_triangles = UINT64_MAX;
        load_scene_text(text, "s.json", options);
      });
  test::expect_linear(scaling, "scene objects");
}

}  // namespace
}  // namespace facet
