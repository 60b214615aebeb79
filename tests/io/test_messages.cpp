// Issue 21, item 6: messages that name the real cause. CR-only OBJ lines are lines; an mtllib
// that is a folder, a device, a link loop or unreadable says which, as a warning; a palette PNG
// naming entries its PLTE lacks is refused; a top-down BMP is read, the right way up; a JPEG over
// the size limit is the limit's error, as PNG, TGA and BMP are.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "io/obj_loader.h"
#include "support/test_support.h"

namespace facet {
namespace {

namespace fs = std::filesystem;

std::string write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

std::string error_of(const std::function<void()>& body) {
  try {
    body();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(Messages, CrOnlyLinesAreLines) {
  const fs::path dir = test::scratch_dir("messages_cr");
  Diagnostics diagnostics;
  const MeshFile model = load_obj(
      write(dir / "mac.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r# end"), Limits{}, diagnostics);
  EXPECT_EQ(model.positions.size(), 3u);
  EXPECT_EQ(model.corners.size(), 3u);
  // A bad number on a CR-only line is named at its own line.
  EXPECT_EQ(error_of([&] {
              load_obj(write(dir / "bad.obj", "v 0 0 0\rv 1 x 0\r"), Limits{}, diagnostics);
            }),
            (dir / "bad.obj").string() + ":2: 'x' is not a finite number");
}

TEST(Messages, MaterialLibrariesThatAreNotFilesSayWhat) {
  const fs::path dir = test::scratch_dir("messages_mtllib");
  fs::create_directories(dir / "folder.mtl");
  fs::create_symlink("loop_b.mtl", dir / "loop_a.mtl");
  fs::create_symlink("loop_a.mtl", dir / "loop_b.mtl");
  struct Case {
    std::string library, says;
  };
  for (const Case& c :
       {Case{"folder.mtl", "is a folder"},
        Case{"/dev/zero", "is not a regular file (a device, FIFO or socket)"},
        Case{"loop_a.mtl", "is a loop of symbolic links"}, Case{"missing.mtl", "not found"}}) {
    SCOPED_TRACE(c.library);
    Diagnostics diagnostics;
    const std::string obj = write(dir / "m.obj", "mtllib " + c.library + "\n" + kTriangle);
    load_obj(obj, Limits{}, diagnostics);
    ASSERT_EQ(diagnostics.warnings().size(), 1u);
    const std::string shown = c.library[0] == '/' ? c.library : (dir / c.library).string();
    EXPECT_EQ(diagnostics.warnings()[0],
              obj + ":1: material library '" + shown + "' " + c.says + "; default material used");
  }
  // One that exists but cannot be read (EIO) is a warning too, like one that is missing.
  Diagnostics diagnostics;
  load_obj(write(dir / "mem.obj", "mtllib /proc/self/mem\n" + kTriangle), Limits{}, diagnostics);
  ASSERT_EQ(diagnostics.warnings().size(), 1u);
  EXPECT_EQ(diagnostics.warnings()[0],
            "/proc/self/mem: cannot read (Input/output error); default material used");
}

void put_be32(std::string& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out += char((v >> shift) & 0xFF);
}

std::string png_chunk(const std::string& type, const std::string& data) {
  std::string out;
  put_be32(out, uint32_t(data.size()));
  const std::string body = type + data;
  out += body;
  put_be32(out, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
  return out;
}

TEST(Messages, PaletteIndicesBeyondThePaletteAreRefused) {
  // 4×1, 8-bit indexed, a PLTE of 2 entries, pixels 0 1 2 3.
  std::string ihdr;
  put_be32(ihdr, 4);
  put_be32(ihdr, 1);
  ihdr += std::string("\x08\x03\x00\x00\x00", 5);
  const std::string row("\x00\x00\x01\x02\x03", 5);
  uLongf packed_size = compressBound(uLong(row.size()));
  std::string packed(packed_size, '\0');
  compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
           reinterpret_cast<const Bytef*>(row.data()), uLong(row.size()));
  packed.resize(packed_size);
  const auto png = [&](const std::string& palette) {
    return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) +
           png_chunk("PLTE", palette) + png_chunk("IDAT", packed) + png_chunk("IEND", "");
  };
  const std::string short_palette = png(std::string("\xFF\x00\x00\x00\xFF\x00", 6));
  EXPECT_EQ(error_of([&] {
              decode_png(reinterpret_cast<const uint8_t*>(short_palette.data()),
                         short_palette.size(), "p.png", Limits{});
            }),
            "p.png: bad PNG: pixel (2, 0) is palette entry 2, but its PLTE has 2");
  // With four entries the same pixels are fine.
  const std::string full = png(std::string("\xFF\x00\x00\x00\xFF\x00\x00\x00\xFF\xFF\xFF\xFF", 12));
  const Image8 image =
      decode_png(reinterpret_cast<const uint8_t*>(full.data()), full.size(), "p.png", Limits{});
  EXPECT_EQ(image.width, 4);
}

std::string bmp_24(int32_t width, int32_t height, const std::vector<uint8_t>& rows) {
  std::string out = "BM";
  auto le32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out += char((v >> (8 * i)) & 0xFF);
  };
  auto le16 = [&](uint16_t v) { out += char(v & 0xFF), out += char(v >> 8); };
  le32(uint32_t(54 + rows.size()));
  le32(0);
  le32(54);
  le32(40);
  le32(uint32_t(width));
  le32(uint32_t(height));
  le16(1);
  le16(24);
  le32(0);
  le32(uint32_t(rows.size()));
  le32(2835);
  le32(2835);
  le32(0);
  le32(0);
  out.append(rows.begin(), rows.end());
  return out;
}

TEST(Messages, TopDownBmpIsReadTheRightWayUp) {
  // Rows as stored: red then blue (BGR, each row padded to 8 bytes). Top-down (height -2): the
  // first stored row is the top; bottom-up (height 2): the last one is.
  const std::vector<uint8_t> rows = {0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0};
  for (int32_t height : {-2, 2}) {
    SCOPED_TRACE(height);
    const std::string bmp = bmp_24(2, height, rows);
    const Image8 image =
        decode_stb(reinterpret_cast<const uint8_t*>(bmp.data()), bmp.size(), "t.bmp", Limits{});
    ASSERT_EQ(image.width, 2);
    ASSERT_EQ(image.height, 2);
    // Image8 rows are top first: red on top for the top-down file.
    const uint8_t top_red = image.pixels[0];
    EXPECT_EQ(top_red, height < 0 ? 255 : 0);
  }
}

TEST(Messages, OversizedJpegIsTheLimitsError) {
  // SOI, a baseline frame header of 20000×20000, EOI: over the default 16384 side limit.
  std::string jpeg("\xFF\xD8\xFF\xC0\x00\x0B\x08\x4E\x20\x4E\x20\x01\x01\x11\x00\xFF\xD9", 17);
  try {
    decode_stb(reinterpret_cast<const uint8_t*>(jpeg.data()), jpeg.size(), "big.jpg", Limits{});
    ADD_FAILURE() << "decoded";
  } catch (const LimitError& e) {
    EXPECT_EQ(std::string(e.what()),
              "big.jpg: image is 20000x20000, over the texture size limit of 16384");
  }
}

}  // namespace
}  // namespace facet
