// Hostile and malformed input (issue 7), table-driven: each case builds its files in a folder of
// its own (nothing big is checked in), runs `facet render` there, and expects exit 2, one line
// "error: ..." naming the file at fault (or no file, where a flag is at fault), no output file,
// at most 12 times the processor time of a trivial run of the same binary and, under a 1 GiB
// address-space limit, no more memory than that.
// Also: --sandbox lets everything inside its folder through.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_process.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

using Bytes = std::string;

void write_file(const fs::path& path, const Bytes& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

void put_u16(Bytes& out, unsigned v) {
  out += char(v & 0xFF);
  out += char(v >> 8);
}
void put_u32_le(Bytes& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out += char(v >> (8 * i));
}
void put_u32_be(Bytes& out, uint32_t v) {
  for (int i = 3; i >= 0; --i) out += char(v >> (8 * i));
}

// An 18-byte TGA header, then `rest`.
Bytes tga(int type, int width, int height, int bits, const Bytes& rest, int map_type = 0,
          int map_length = 0, int map_bits = 0) {
  Bytes out;
  out += char(0);
  out += char(map_type);
  out += char(type);
  put_u16(out, 0);
  put_u16(out, map_length);
  out += char(map_bits);
  put_u16(out, 0);
  put_u16(out, 0);
  put_u16(out, width);
  put_u16(out, height);
  out += char(bits);
  out += char(0x20);
  return out + rest;
}

Bytes png_chunk(const char* type, const Bytes& data) {
  Bytes out;
  put_u32_be(out, uint32_t(data.size()));
  Bytes body = std::string(type, 4) + data;
  out += body;
  put_u32_be(out,
             uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
  return out;
}

Bytes png_ihdr(uint32_t width, uint32_t height, int depth, int colour) {
  Bytes ihdr;
  put_u32_be(ihdr, width);
  put_u32_be(ihdr, height);
  ihdr += char(depth);
  ihdr += char(colour);
  ihdr += std::string(3, '\0');
  return "\x89PNG\r\n\x1a\n" + png_chunk("IHDR", ihdr);
}

// A PNG of `height` rows of `row_bytes` zero bytes (filter 0), deflated as it streams: a 16384²
// RGBA bomb of 1 GiB of pixels is a file of about 1 MB.
Bytes zero_png(uint32_t width, uint32_t height, int depth, int colour, size_t row_bytes) {
  z_stream z{};
  deflateInit(&z, 9);
  std::vector<unsigned char> row(row_bytes + 1, 0), out(1 << 16);
  Bytes idat;
  for (uint32_t y = 0; y <= height; ++y) {
    const bool last = y == height;
    z.next_in = row.data();
    z.avail_in = last ? 0 : uInt(row.size());
    do {
      z.next_out = out.data();
      z.avail_out = uInt(out.size());
      deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
      idat.append(reinterpret_cast<char*>(out.data()), out.size() - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  return png_ihdr(width, height, depth, colour) + png_chunk("IDAT", idat) + png_chunk("IEND", "");
}

Bytes small_png() {
  return zero_png(4, 4, 8, 2, 12);
}

Bytes bmp_header(int32_t width, int32_t height, int bits) {
  Bytes out = "BM";
  put_u32_le(out, 54);
  put_u32_le(out, 0);
  put_u32_le(out, 54);
  put_u32_le(out, 40);
  put_u32_le(out, uint32_t(width));
  put_u32_le(out, uint32_t(height));
  put_u16(out, 1);
  put_u16(out, bits);
  out += std::string(24, '\0');
  return out;
}

// A baseline JPEG's first segments: SOI, a DQT, a SOF0 of the given size (grey).
Bytes jpeg_head(int width, int height) {
  Bytes out = "\xFF\xD8";
  out += "\xFF\xDB";
  out += char(0);
  out += char(67);
  out += char(0);
  out += std::string(64, char(1));
  out += "\xFF\xC0";
  out += char(0);
  out += char(11);
  out += char(8);
  out += char(height >> 8);
  out += char(height & 0xFF);
  out += char(width >> 8);
  out += char(width & 0xFF);
  out += char(1);
  out += "\x01\x11";
  out += char(0);
  return out;
}

const char* kOneTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// A scene whose cube uses `texture` as its map_kd.
Bytes textured(const std::string& texture) {
  return "{\"image\": {\"width\": 16, \"height\": 16},\n \"objects\": [{\"primitive\": \"cube\", "
         "\"material\": {\"map_kd\": \"" +
         texture + "\"}}]}\n";
}
Bytes meshed(const std::string& mesh) {
  return "{\"objects\": [{\"mesh\": \"" + mesh + "\"}]}\n";
}

struct Case {
  std::string name;
  // Builds the case's files in `dir` (the working folder) and `outside` (its parent's
  // "outside" folder, for sandbox escapes).
  std::function<void(const fs::path& dir, const fs::path& outside)> setup;
  std::vector<std::string> args;  // after "render", before "-o out.png"
  std::string names;              // what the error line must start with after "error: "
};

// `root` is the folder of every case folder; "../outside" from a case folder is a folder
// outside its sandbox.
std::vector<Case> hostile_cases(const fs::path& root) {
  auto file = [](const std::string& name, Bytes bytes) {
    return [name, bytes](const fs::path& dir, const fs::path&) { write_file(dir / name, bytes); };
  };
  auto scene_with = [](Bytes scene, const std::string& name, Bytes bytes) {
    return [scene, name, bytes](const fs::path& dir, const fs::path&) {
      write_file(dir / "scene.json", scene);
      if (!name.empty()) write_file(dir / name, bytes);
    };
  };
  auto scene_with_link = [](Bytes scene, const std::string& name, const std::string& target) {
    return [scene, name, target](const fs::path& dir, const fs::path&) {
      write_file(dir / "scene.json", scene);
      fs::create_symlink(target, dir / name);
    };
  };
  std::vector<Case> cases;
  auto add = [&](std::string name, auto setup, std::vector<std::string> args, std::string names) {
    cases.push_back({std::move(name), setup, std::move(args), std::move(names)});
  };

  // ---- OBJ, a bare model ------------------------------------------------------------------
  const std::string obj = kOneTriangle;
  add("obj truncated in a vertex", file("m.obj", obj.substr(0, 12)), {"m.obj"}, "m.obj:2: ");
  add("obj truncated in a face", file("m.obj", obj.substr(0, obj.size() - 3)), {"m.obj"},
      "m.obj:4: ");
  add("obj truncated after a slash", file("m.obj", obj.substr(0, obj.size() - 1) + "/"), {"m.obj"},
      "m.obj:4: ");
  add("obj index past 2^63", file("m.obj", obj + "f 1 2 99999999999999999999\n"), {"m.obj"},
      "m.obj:5: ");
  add("obj negative index before the start", file("m.obj", obj + "f -4 1 2\n"), {"m.obj"},
      "m.obj:5: ");
  add("obj coordinate 1e39 (float overflow)", file("m.obj", "v 1e39 0 0\n" + obj), {"m.obj"},
      "m.obj:1: ");
  add("obj binary garbage (--strict)",
      file("m.obj", Bytes("\x7f"
                          "ELF\x02\x01\x01\0\0\0 x\n\xff\xfe",
                          16)),
      {"m.obj", "--strict"}, "m.obj:1: ");
  add(
      "obj of 10^7 faces on one vertex",
      [](const fs::path& dir, const fs::path&) {
        std::ofstream out(dir / "m.obj", std::ios::binary);
        out << "v 0 0 0\n";
        const std::string faces = [] {
          std::string block;
          for (int i = 0; i < 100000; ++i) block += "f 1 1 1\n";
          return block;
        }();
        for (int i = 0; i < 100; ++i) out << faces;
      },
      // The line of the first triangle over the limit: under this test's 1 GiB address space,
      // Limits::for_this_process's (a quarter of it at 640 bytes a triangle: 419,430); a
      // sanitizer build runs without that limit, so with the default 8,000,000.
      {"m.obj"}, facet::test::kSanitizerBuild ? "m.obj:8000002: " : "m.obj:419432: ");
  add(
      "obj claiming 2 GiB + 1 bytes (sparse)",
      [](const fs::path& dir, const fs::path&) {
        write_file(dir / "m.obj", "");
        fs::resize_file(dir / "m.obj", (2ull << 30) + 1);
      },
      {"m.obj"}, "m.obj: ");
  add(
      "obj that is a folder",
      [](const fs::path& dir, const fs::path&) { fs::create_directory(dir / "m.obj"); }, {"m.obj"},
      "m.obj: ");
  add(
      "obj that is /dev/zero",
      [](const fs::path& dir, const fs::path&) { fs::create_symlink("/dev/zero", dir / "m.obj"); },
      {"m.obj"}, "m.obj: ");
  add(
      "obj that is a FIFO with no writer",
      [](const fs::path& dir, const fs::path&) { mkfifo((dir / "m.obj").c_str(), 0644); },
      {"m.obj"}, "m.obj: ");
  add(
      "obj mtllib escaping the sandbox",
      [](const fs::path& dir, const fs::path& outside) {
        write_file(outside / "x.mtl", "newmtl m\n");
        write_file(dir / "m.obj", "mtllib ../outside/x.mtl\n" + std::string(kOneTriangle));
      },
      {"m.obj", "--sandbox", "."}, "../outside/x.mtl: ");
  add(
      "mtl truncated in a colour",
      [](const fs::path& dir, const fs::path&) {
        write_file(dir / "m.mtl", "newmtl m\nKd 0.5 0.");
        write_file(dir / "m.obj", "mtllib m.mtl\n" + std::string(kOneTriangle));
      },
      {"m.obj"}, "m.mtl:2: ");
  add(
      "mtl texture option without its argument",
      [](const fs::path& dir, const fs::path&) {
        write_file(dir / "m.mtl", "newmtl m\nmap_Kd -s\n");
        write_file(dir / "m.obj", "mtllib m.mtl\n" + std::string(kOneTriangle));
      },
      {"m.obj"}, "m.mtl:2: ");

  // ---- PLY and STL, bare models -----------------------------------------------------------
  const std::string ply_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list int int "
      "vertex_indices\nend_header\n";
  const std::string ply_vertices(36, '\0');
  Bytes ply_faces;
  put_u32_le(ply_faces, 3);
  for (uint32_t i = 0; i < 3; ++i) put_u32_le(ply_faces, i);
  add("ply truncated in a face", file("m.ply", ply_header + ply_vertices + ply_faces.substr(0, 10)),
      {"m.ply"}, "m.ply: ");
  Bytes ply_huge_list;
  put_u32_le(ply_huge_list, 0x7FFFFFFF);
  add("ply face of 2^31 corners", file("m.ply", ply_header + ply_vertices + ply_huge_list),
      {"m.ply"}, "m.ply: ");
  Bytes ply_huge = ply_header + ply_vertices + ply_faces;
  ply_huge.replace(ply_huge.find("vertex 3"), 8, "vertex 1099511627776");
  add("ply header claiming 2^40 vertices", file("m.ply", ply_huge), {"m.ply"}, "m.ply:3: ");
  Bytes stl(80, ' ');
  put_u32_le(stl, 0xFFFFFFFF);
  add("stl binary claiming 2^32-1 facets", file("m.stl", stl + Bytes(100, '\0')), {"m.stl"},
      "m.stl: ");
  Bytes stl_101 = "solid but binary" + Bytes(64, ' ');
  put_u32_le(stl_101, 101);
  stl_101 += Bytes(50 * 101, '\0');
  add("stl 101 facets over --max-triangles 100", file("m.stl", stl_101),
      {"m.stl", "--max-triangles", "100"}, "m.stl: ");
  add("stl ascii without endsolid",
      file("m.stl",
           "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
           "vertex 0 1 0\nendloop\nendfacet\n"),
      {"m.stl"}, "m.stl:8: ");

  // ---- scene JSON -------------------------------------------------------------------------
  const Bytes scene =
      "{\n  \"camera\": {\"position\": [0, 1, 4]},\n  \"objects\": [{\"primitive\": "
      "\"cube\"}]\n}\n";
  add("json truncated in an array", file("scene.json", scene.substr(0, 30)), {"scene.json"},
      "scene.json:2: ");
  add("json truncated in a string", file("scene.json", scene.substr(0, 60)), {"scene.json"},
      "scene.json:3: ");
  add("json that is a PNG (wrong magic)", file("scene.json", small_png()), {"scene.json"},
      "scene.json:1: ");
  add("json nested 100000 deep", file("scene.json", std::string(100000, '[')), {"scene.json"},
      "scene.json:1: ");
  add(
      "json of 3 million numbers",
      [](const fs::path& dir, const fs::path&) {
        std::string text = "{\"ambient\": [0";
        for (int i = 0; i < 3000000; ++i) text += ",0";
        write_file(dir / "scene.json", text + "]}");
      },
      {"scene.json"}, "scene.json:1: ");
  add("json key of 10 MB", file("scene.json", "{\"" + std::string(10 << 20, 'k') + "\": 1}"),
      {"scene.json"}, "scene.json:1: ");
  add("json NaN literal", file("scene.json", "{\"ambient\": [NaN, 0, 0]}"), {"scene.json"},
      "scene.json:1: ");
  add("json number 1e999 (infinite)", file("scene.json", "{\"ambient\": [1e999, 0, 0]}"),
      {"scene.json"}, "scene.json:1: ");
  add(
      "json claiming 2 GiB + 1 bytes (sparse)",
      [](const fs::path& dir, const fs::path&) {
        write_file(dir / "scene.json", "");
        fs::resize_file(dir / "scene.json", (2ull << 30) + 1);
      },
      {"scene.json"}, "scene.json: ");
  add("scene naming itself as its mesh", file("scene.json", meshed("scene.json")), {"scene.json"},
      "scene.json: ");
  add(
      "scene file outside the sandbox",
      [](const fs::path&, const fs::path& outside) { write_file(outside / "s.json", "{}"); },
      {"../outside/s.json", "--sandbox", "."}, "../outside/s.json: ");
  add(
      "mesh escaping the sandbox with ..",
      [](const fs::path& dir, const fs::path& outside) {
        write_file(outside / "m.obj", kOneTriangle);
        write_file(dir / "scene.json", meshed("sub/../../outside/m.obj"));
      },
      {"scene.json", "--sandbox", "."}, "sub/../../outside/m.obj: ");  // as the scene wrote it
  const std::string absolute = (root / "outside" / "m.obj").string();
  add(
      "mesh at an absolute path outside the sandbox",
      [absolute](const fs::path& dir, const fs::path& outside) {
        write_file(outside / "m.obj", kOneTriangle);
        write_file(dir / "scene.json", meshed(absolute));
      },
      {"scene.json", "--sandbox", "."}, absolute + ": ");
  add(
      "mesh through a symlink out of the sandbox",
      [](const fs::path& dir, const fs::path& outside) {
        write_file(outside / "m.obj", kOneTriangle);
        write_file(dir / "scene.json", meshed("link/m.obj"));
        fs::create_directory_symlink(outside, dir / "link");
      },
      {"scene.json", "--sandbox", "."}, "link/m.obj: ");
  add(
      "texture through a symlink out of the sandbox",
      [](const fs::path& dir, const fs::path& outside) {
        write_file(outside / "t.png", small_png());
        write_file(dir / "scene.json", textured("t.png"));
        fs::create_symlink(outside / "t.png", dir / "t.png");
      },
      {"scene.json", "--sandbox", "."}, "t.png: ");
  add(
      "MTL texture escaping the sandbox",
      [](const fs::path& dir, const fs::path& outside) {
        write_file(outside / "t.png", small_png());
        write_file(dir / "m.mtl", "newmtl m\nmap_Kd ../outside/t.png\n");
        write_file(dir / "m.obj", "mtllib m.mtl\nusemtl m\n" + std::string(kOneTriangle));
      },
      {"m.obj", "--sandbox", "."}, "../outside/t.png: ");
  add("sphere of 4096 x 4096 segments",
      file("scene.json",
           "{\"objects\": [{\"primitive\": \"sphere\", \"segments\": 4096, \"rings\": 4096}]}"),
      {"scene.json"}, "scene.json:1: ");
  add(
      "700000 cubes",
      [](const fs::path& dir, const fs::path&) {
        std::string text = "{\"objects\": [";
        for (int i = 0; i < 700000; ++i) text += "{\"primitive\": \"cube\"},\n";
        text += "{\"primitive\": \"cube\"}]}";
        write_file(dir / "scene.json", text);
      },
      {"scene.json"}, "scene.json:");
  add("image 16384x16384 at ssaa 2",
      file("scene.json",
           "{\"image\": {\"width\": 16384, \"height\": 16384}, \"render\": {\"ssaa\": 2}}"),
      {"scene.json"}, "");
  add(
      "64 point lights with 16384² shadow maps",
      [](const fs::path& dir, const fs::path&) {
        std::string text =
            "{\"render\": {\"shadows\": \"map\", \"shadow_map_size\": 16384}, \"lights\": [";
        for (int i = 0; i < 64; ++i) text += std::string(i ? "," : "") + "{\"type\": \"point\"}";
        write_file(dir / "scene.json", text + "], \"objects\": [{\"primitive\": \"cube\"}]}");
      },
      {"scene.json"}, "");

  // ---- textures: over a limit is an error; merely broken is a warning, an error with --strict
  add("TGA header 65535x65535",
      scene_with(textured("t.tga"), "t.tga", tga(2, 65535, 65535, 24, "")), {"scene.json"},
      "t.tga: ");
  add("TGA truncated in the header (--strict)",
      scene_with(textured("t.tga"), "t.tga", tga(2, 2, 2, 24, "").substr(0, 10)),
      {"scene.json", "--strict"}, "t.tga: ");
  add("TGA truncated in the colour map (--strict)",
      scene_with(textured("t.tga"), "t.tga", tga(1, 2, 2, 8, "\x01\x02", 1, 256, 24)),
      {"scene.json", "--strict"}, "t.tga: ");
  add("TGA truncated in the pixels (--strict)",
      scene_with(textured("t.tga"), "t.tga", tga(2, 4, 4, 24, Bytes(20, 'x'))),
      {"scene.json", "--strict"}, "t.tga: ");
  add("TGA RLE packet past the end (--strict)",
      scene_with(textured("t.tga"), "t.tga", tga(10, 4, 4, 24, "\xFF\x01\x02\x03")),
      {"scene.json", "--strict"}, "t.tga: ");
  add("TGA of unknown image type 42 (--strict)",
      scene_with(textured("t.tga"), "t.tga", tga(42, 2, 2, 24, Bytes(12, 'x'))),
      {"scene.json", "--strict"}, "t.tga: ");
  add("PNG with a wrong signature (--strict)",
      scene_with(textured("t.png"), "t.png", "\x89PNX" + small_png().substr(4)),
      {"scene.json", "--strict"}, "t.png: ");
  add("PNG IHDR width 2^31 (--strict)",
      scene_with(textured("t.png"), "t.png",
                 png_ihdr(0x80000000u, 1, 8, 2) + png_chunk("IEND", "")),
      {"scene.json", "--strict"}, "t.png: ");
  add("PNG IHDR 2^31-1 x 2^31-1",
      scene_with(textured("t.png"), "t.png",
                 png_ihdr(0x7FFFFFFFu, 0x7FFFFFFFu, 8, 6) + png_chunk("IEND", "")),
      {"scene.json"}, "t.png: ");
  add("PNG truncated in IHDR (--strict)",
      scene_with(textured("t.png"), "t.png", small_png().substr(0, 20)), {"scene.json", "--strict"},
      "t.png: ");
  add("PNG truncated in IDAT (--strict)",
      scene_with(textured("t.png"), "t.png", small_png().substr(0, 45)), {"scene.json", "--strict"},
      "t.png: ");
  add("PNG decompression bomb 16384² RGBA",
      scene_with(textured("t.png"), "t.png", zero_png(16384, 16384, 8, 6, 16384 * 4)),
      {"scene.json"}, "t.png: ");
  add("PNG bomb 4096² under --max-texture-memory 64 MiB",
      scene_with(textured("t.png"), "t.png", zero_png(4096, 4096, 8, 6, 4096 * 4)),
      {"scene.json", "--max-texture-memory", "67108864"}, "t.png: ");
  add("JPEG truncated after SOF (--strict)",
      scene_with(textured("t.jpg"), "t.jpg", jpeg_head(8, 8)), {"scene.json", "--strict"},
      "t.jpg: ");
  add("JPEG SOF 65500x65500 (--strict)",
      scene_with(textured("t.jpg"), "t.jpg", jpeg_head(65500, 65500) + "\xFF\xD9"),
      {"scene.json", "--strict"}, "t.jpg: ");
  add("JPEG Huffman table over 256 codes (--strict)",
      scene_with(textured("t.jpg"), "t.jpg",
                 Bytes("\xFF\xD8\xFF\xC4\x00\x13\x00", 7) + Bytes(16, char(255)) + "\xFF\xD9"),
      {"scene.json", "--strict"}, "t.jpg: ");
  add("BMP header 16384x16384 with no pixels",
      scene_with(textured("t.bmp"), "t.bmp", bmp_header(16384, 16384, 24)), {"scene.json"},
      "t.bmp: ");
  add("BMP truncated in the header (--strict)",
      scene_with(textured("t.bmp"), "t.bmp", bmp_header(4, 4, 24).substr(0, 30)),
      {"scene.json", "--strict"}, "t.bmp: ");
  add(
      "texture that is a folder (--strict)",
      [](const fs::path& dir, const fs::path&) {
        write_file(dir / "scene.json", textured("t.png"));
        fs::create_directory(dir / "t.png");
      },
      {"scene.json", "--strict"}, "t.png: ");
  add("texture that is /dev/zero (--strict)",
      scene_with_link(textured("t.tga"), "t.tga", "/dev/zero"), {"scene.json", "--strict"},
      "t.tga: ");
  add(
      "texture claiming 2 GiB + 1 bytes (sparse)",
      [](const fs::path& dir, const fs::path&) {
        write_file(dir / "scene.json", textured("t.png"));
        write_file(dir / "t.png", "");
        fs::resize_file(dir / "t.png", (2ull << 30) + 1);
      },
      {"scene.json"}, "t.png: ");

  // ---- flags ------------------------------------------------------------------------------
  add(
      "--size 16384x16384 --msaa 8 (over --max-memory 4 GiB)",
      [](const fs::path&, const fs::path&) {},
      {"demo", "--size", "16384x16384", "--msaa", "8", "--max-memory", "4294967296"}, "");
  add(
      "--threads 100000", [](const fs::path&, const fs::path&) {}, {"demo", "--threads", "100000"},
      "");
  add(
      "--camera-pos nan,0,0", [](const fs::path&, const fs::path&) {},
      {"demo", "--camera-pos", "nan,0,0"}, "");
  add(
      "--sandbox that does not exist", [](const fs::path&, const fs::path&) {},
      {"demo", "--sandbox", "no/such/folder"}, "no/such/folder: ");
  return cases;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    names.insert(fs::relative(entry.path(), dir).string());
  return names;
}

TEST(Hostile, EveryCaseIsACleanErrorWithBoundedWorkAndOneGiB) {
  const fs::path root = facet::test::scratch_dir("hostile");
  const std::vector<Case> cases = hostile_cases(root);
  ASSERT_GE(cases.size(), 40u);
  // The processor time of each case is bounded by that of a trivial input run by the same
  // binary, not by seconds: the demo at 64x48 (scene building, seven 2048² shadow faces, the
  // encode; 0.17 s in a release build on the 2-core development machine, where the costliest
  // case takes 0.5 s). A quadratic loader or a decoder that inflates a bomb costs tens to
  // hundreds of times that, on a slow machine or a sanitizer build alike. The least of three
  // runs, since a loaded machine only ever adds to it.
  const fs::path trivial = root / "trivial";
  fs::create_directories(trivial);
  double trivial_cpu_s = 1e9;
  for (int i = 0; i < 3; ++i) {
    const facet::test::RunResult r = facet::test::run_facet(
        {"render", "demo", "--size", "64x48", "-o", "out.png"}, trivial.string(), trivial.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    trivial_cpu_s = std::min(trivial_cpu_s, r.cpu_s);
  }
  constexpr double kTrivialRuns = 12;
  const double cpu_budget_s = kTrivialRuns * trivial_cpu_s;
  std::printf("processor time budget per case: %.0f x %.3f s = %.2f s\n", kTrivialRuns,
              trivial_cpu_s, cpu_budget_s);
  // In a sanitizer build the address space cannot be capped (ASan reserves terabytes): the
  // memory budget is the release build's.
  facet::test::RunOptions options;
  options.address_space_bytes = facet::test::kSanitizerBuild ? 0 : 1ull << 30;
  std::ofstream table(root / "results.md");
  table << "| case | exit | CPU s | peak MiB | error |\n|---|---:|---:|---:|---|\n";
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    SCOPED_TRACE(c.name);
    const fs::path dir = root / ("case" + std::to_string(i)),
                   io = root / ("io" + std::to_string(i));
    const fs::path outside = root / ("case" + std::to_string(i) + ".outside");
    fs::create_directories(dir);
    fs::create_directories(io);
    fs::create_directories(outside);
    // The cases refer to the outside folder as ../outside: make that name point at this case's.
    fs::remove(root / "outside");
    fs::create_directory_symlink(outside.filename(), root / "outside");
    c.setup(dir, outside);
    const std::set<std::string> before = listing(dir);

    std::vector<std::string> args = {"render"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"-o", "out.png"});
    const facet::test::RunResult r =
        facet::test::run_facet(args, dir.string(), io.string(), options);

    const std::string error = r.err.substr(0, r.err.find('\n'));
    table << "| " << c.name << " | " << r.exit_code << " | " << r.cpu_s << " | "
          << r.max_rss_kb / 1024 << " | `" << error.substr(0, 160) << "` |\n";
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(!r.err.empty() && r.err.find('\n') == r.err.size() - 1)
        << "stderr must be one line: " << r.err.substr(0, 2000);
    EXPECT_EQ(r.err.rfind("error: " + c.names, 0), 0u) << "expected error: " << c.names << "...\n"
                                                       << r.err.substr(0, 2000);
    EXPECT_LT(r.err.size(), 2000u);
    EXPECT_LT(r.cpu_s, cpu_budget_s);
    EXPECT_LT(r.max_rss_kb, 1 << 20);
    EXPECT_EQ(listing(dir), before) << "facet left a file behind";
    EXPECT_EQ(r.out, "");
    // Free the big inputs at once: the 80 MB OBJ, the sparse files.
    fs::remove_all(dir);
  }
  fs::remove(root / "outside");
}

// The other side of --sandbox: a scene, its mesh, MTL and textures all inside the folder (some
// through a symlink that stays inside, some through "..") render as without it.
TEST(Hostile, SandboxLetsEverythingInsideThrough) {
  const fs::path dir = facet::test::scratch_dir("sandbox_inside");
  const fs::path io = facet::test::scratch_dir("sandbox_inside.io");
  write_file(dir / "models/m.mtl", "newmtl m\nmap_Kd ../textures/t.png\n");
  write_file(dir / "models/m.obj",
             "mtllib m.mtl\nusemtl m\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
             "f 1/1 2/2 3/3\n");
  write_file(dir / "textures/t.png", small_png());
  fs::create_directory_symlink("models", dir / "alias");
  write_file(dir / "scenes/scene.json",
             "{\"image\": {\"width\": 16, \"height\": 16}, \"ambient\": [1, 1, 1],"
             " \"objects\": [{\"mesh\": \"../alias/m.obj\"},"
             " {\"primitive\": \"cube\", \"material\": {\"map_kd\": \"../textures/t.png\"}}]}");
  const facet::test::RunResult r = facet::test::run_facet(
      {"render", "scenes/scene.json", "-o", "out.png", "--sandbox", ".", "--strict"}, dir.string(),
      io.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::is_regular_file(dir / "out.png"));
  // And the same with the sandbox given as an absolute path with a trailing slash.
  const facet::test::RunResult a = facet::test::run_facet(
      {"render", "scenes/scene.json", "-o", "out2.png", "--sandbox", dir.string() + "/"},
      dir.string(), io.string());
  EXPECT_EQ(a.exit_code, 0) << a.err;
}

}  // namespace

namespace {

// Issue 21, item 3: a second thread swaps the folder box/sub (holding t.png, 4×4) with a
// symbolic link to ../outside (holding t.png, 6×6) over and over with renameat2(RENAME_EXCHANGE)
// while `facet info scene.json --sandbox .` runs in box. Every run must see the inside file or
// refuse (the swap caught: a folder became a link); none may read the outside one. The path is
// checked once and then opened beneath the sandbox without following links (openat2
// RESOLVE_BENEATH | RESOLVE_NO_SYMLINKS), so a swap between the two cannot redirect it.
TEST(Hostile, SandboxSwapRaceNeverEscapes) {
  const fs::path root = facet::test::scratch_dir("sandbox_race");
  const fs::path io = facet::test::scratch_dir("sandbox_race.io");
  write_file(root / "box/sub/t.png", small_png());
  write_file(root / "outside/t.png", zero_png(6, 6, 8, 2, 18));
  fs::create_directory_symlink("../outside", root / "box/link");
  write_file(root / "box/scene.json",
             R"({"objects": [{"primitive": "cube", "material": {"map_kd": "sub/t.png"}}]})");
  std::atomic<bool> stop{false};
  std::atomic<long> swaps{0};
  std::thread swapper([&] {
    const std::string sub = (root / "box/sub").string(), link = (root / "box/link").string();
    while (!stop.load()) {
      if (renameat2(AT_FDCWD, sub.c_str(), AT_FDCWD, link.c_str(), RENAME_EXCHANGE) == 0) ++swaps;
    }
  });
  const int runs = facet::test::kSanitizerBuild ? 200 : 2000;
  int inside = 0, refused = 0, escaped = 0, other = 0;
  for (int i = 0; i < runs; ++i) {
    const facet::test::RunResult r = facet::test::run_facet(
        {"info", "scene.json", "--sandbox", "."}, (root / "box").string(), io.string());
    if (r.exit_code == 0 && r.out.find("(4x4)") != std::string::npos) {
      ++inside;
    } else if (r.out.find("(6x6)") != std::string::npos) {
      ++escaped;
    } else if (r.exit_code == 2 && r.err.rfind("error: ", 0) == 0 &&
               r.err.find('\n') == r.err.size() - 1) {
      ++refused;  // the link seen at the check ("outside the sandbox") or at the open
    } else {
      ++other;
      ADD_FAILURE() << "exit " << r.exit_code << "\nstdout: " << r.out << "\nstderr: " << r.err;
    }
  }
  stop = true;
  swapper.join();
  std::printf("  %d runs during %ld swaps: inside file %d, refused %d, escaped %d\n", runs,
              swaps.load(), inside, refused, escaped);
  EXPECT_EQ(escaped, 0);
  EXPECT_EQ(other, 0);
  EXPECT_GT(inside, 0);
  EXPECT_GT(refused, 0);
}

}  // namespace

namespace {

// Issue 21, item 2: under a 2 GiB address space and the default limits, which facet lowers to
// the memory the process may use (Limits::for_this_process), the bombs are refused from their
// headers: a 12000×12000 PNG of zeros (about 0.4 MB), the same size declared by a 17-byte
// baseline or progressive JPEG and by a 4.5 MB RLE TGA, and the 63 MB OBJ of 7.9M faces on one
// triangle (from its prescan). Each exits 2 with one line naming its file; the MTL defining one
// name 2M times, alone and named by 200k mtllib lines, renders with one warning line. All in
// under 2 s of processor time: no bad_alloc, no exit 1, no kill.
TEST(Hostile, BombsUnderTwoGiBAreRefusedBeforeTheirAllocation) {
  const fs::path io = facet::test::scratch_dir("bombs.io");
  std::string rle;  // 12000² pixels as RLE packets of 128 grey-ish pixels
  for (uint64_t p = 0; p < 12000ull * 12000 / 128; ++p) rle += std::string("\xFF\x10\x20\x30", 4);
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
  std::string faces = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";  // the issue's 63 MB, just under 8M
  for (int i = 0; i < 7900000; ++i) faces += "f 1 2 3\n";
  std::string names;  // one name defined 2M times: 1.08 GB and 2M warnings once
  for (int i = 0; i < 2000000; ++i) names += "newmtl a\nKd 1 0 0\n";
  std::string libraries;  // one library named 200k times: read 200k times once
  for (int i = 0; i < 200000; ++i) libraries += "mtllib names.mtl\n";
  const std::string sof("\x00\x0B\x08\x2E\xE0\x2E\xE0\x01\x01\x11\x00\xFF\xD9", 13);
  // Each is refused with exit 2 and one error line, or renders with exit 0 and one warning
  // line; `first` is how that line starts.
  const struct {
    std::string name, bytes;
    int exit_code;
    std::string first;
  } cases[] = {
      {"zeros.png", zero_png(12000, 12000, 8, 2, 36000), 2,
       "error: zeros.png: image is 12000x12000"},
      {"big.jpg", std::string("\xFF\xD8\xFF\xC0", 4) + sof, 2,
       "error: big.jpg: image is 12000x12000"},
      {"progressive.jpg", std::string("\xFF\xD8\xFF\xC2", 4) + sof, 2,
       "error: progressive.jpg: image is 12000x12000"},
      {"big.tga", tga(10, 12000, 12000, 24, rle), 2, "error: big.tga: image is 12000x12000"},
      {"faces.obj", faces, 2, "error: faces.obj:"},
      {"names.obj", "mtllib names.mtl\n" + triangle, 0,
       "warning: names.mtl:3: material 'a' defined again; the first one is used (1999999 times"},
      {"libraries.obj", libraries + triangle, 0,
       "warning: names.mtl:3: material 'a' defined again; the first one is used (1999999 times"},
  };
  // A sanitizer reserves terabytes of address space, so no RLIMIT_AS can apply there: it is
  // given the limits a 2 GiB process derives instead (a quarter each for textures and for
  // triangles at 640 bytes), which is what is being checked.
  facet::test::RunOptions two_gib;
  if (!facet::test::kSanitizerBuild) two_gib.address_space_bytes = 2ull << 30;
  const std::vector<std::string> derived = {"--max-texture-memory", "536870912", "--max-triangles",
                                            "838860"};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = facet::test::scratch_dir("bombs." + c.name);
    write_file(dir / c.name, c.bytes);
    if (c.exit_code == 0) write_file(dir / "names.mtl", names);
    std::vector<std::string> args = {"render", c.name, "-o", "out.png", "--size", "64x48"};
    if (facet::test::kSanitizerBuild) args.insert(args.end(), derived.begin(), derived.end());
    if (c.name.find(".obj") == std::string::npos) {
      write_file(dir / "scene.json", textured(c.name));
      args[1] = "scene.json";
    }
    const facet::test::RunResult r =
        facet::test::run_facet(args, dir.string(), io.string(), two_gib);
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    EXPECT_EQ(r.err.rfind(c.first, 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_LT(r.cpu_s, facet::test::kSanitizerBuild ? 20.0 : 2.0);
    EXPECT_EQ(fs::exists(dir / "out.png"), c.exit_code == 0);
    // (No peak memory: a forked child's maxrss starts at this test's own, with its inputs.)
    std::printf("  %s (%zu bytes): exit %d in %.3f s of CPU: %s", c.name.c_str(), c.bytes.size(),
                r.exit_code, r.cpu_s, r.err.c_str());
  }
}

}  // namespace
