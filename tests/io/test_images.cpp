// Image I/O: the TGA decoder against the TrueVision/image-rs reference decodes and hand-built
// files (every type, depth and origin, every truncation), PNG strictness (CRC, truncation,
// decompression bombs), JPEG/BMP through stb, and the atomic writers' bytes on disk.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "io/image_io.h"
#include "support/test_support.h"

namespace facet {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

// ---------------------------------------------------------------------------------------------
// Helpers

void put_u16(Bytes& out, unsigned v) {
  out.push_back(static_cast<uint8_t>(v & 0xFF));
  out.push_back(static_cast<uint8_t>(v >> 8));
}

void put_u32_be(Bytes& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void put_u32_le(Bytes& out, uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

struct TgaSpec {
  uint8_t id_length = 0;
  uint8_t colour_map_type = 0;
  uint8_t image_type = 2;
  uint16_t map_first = 0;
  uint16_t map_length = 0;
  uint8_t map_bits = 0;
  uint16_t width = 1;
  uint16_t height = 1;
  uint8_t pixel_bits = 24;
  uint8_t descriptor = 0;
};

// An 18-byte TGA header, the ID field (filled with 'I'), then `map` and `pixels` verbatim.
Bytes make_tga(const TgaSpec& s, const Bytes& pixels, const Bytes& map = {}) {
  Bytes out = {s.id_length, s.colour_map_type, s.image_type};
  put_u16(out, s.map_first);
  put_u16(out, s.map_length);
  out.push_back(s.map_bits);
  put_u16(out, 0);  // x origin
  put_u16(out, 0);  // y origin
  put_u16(out, s.width);
  put_u16(out, s.height);
  out.push_back(s.pixel_bits);
  out.push_back(s.descriptor);
  out.insert(out.end(), s.id_length, 'I');
  out.insert(out.end(), map.begin(), map.end());
  out.insert(out.end(), pixels.begin(), pixels.end());
  return out;
}

Image8 decode_tga_bytes(const Bytes& bytes, const Limits& limits = {}) {
  return decode_tga(bytes.data(), bytes.size(), "test.tga", limits);
}

// Runs `decode` and checks it throws an InputError naming the file.
template <typename Decode>
void expect_input_error(Decode decode, const std::string& name, const std::string& context) {
  try {
    decode();
    ADD_FAILURE() << context << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(name + ": ", 0), 0u) << context << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << context << ": wrong exception type: " << e.what();
  }
}

void expect_tga_error(const Bytes& bytes, const std::string& context, const Limits& limits = {}) {
  expect_input_error([&] { decode_tga_bytes(bytes, limits); }, "test.tga", context);
}

void expect_image(const Image8& image, int width, int height, int channels, const Bytes& pixels) {
  EXPECT_EQ(image.width, width);
  EXPECT_EQ(image.height, height);
  EXPECT_EQ(image.channels, channels);
  EXPECT_EQ(image.pixels, pixels);
}

// CRC-32 as PNG defines it (ISO 3309, reflected polynomial 0xEDB88320), computed bitwise.
uint32_t png_crc(const uint8_t* data, size_t size) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

void put_png_chunk(Bytes& out, const char type[4], const Bytes& data) {
  put_u32_be(out, static_cast<uint32_t>(data.size()));
  const size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put_u32_be(out, png_crc(out.data() + type_at, 4 + data.size()));
}

const Bytes kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

Bytes ihdr_data(uint32_t width, uint32_t height, uint8_t bit_depth, uint8_t colour_type) {
  Bytes d;
  put_u32_be(d, width);
  put_u32_be(d, height);
  d.insert(d.end(), {bit_depth, colour_type, 0, 0, 0});
  return d;
}

// A zlib stream holding `data` in one stored (uncompressed) DEFLATE block, so tests can build
// PNGs of any format without a compressor.
Bytes zlib_stored(const Bytes& data) {
  Bytes out = {0x78, 0x01, 0x01};  // zlib header; final stored block
  put_u16(out, static_cast<unsigned>(data.size()));
  put_u16(out, static_cast<unsigned>(~data.size() & 0xFFFF));
  out.insert(out.end(), data.begin(), data.end());
  uint32_t a = 1, b = 0;  // Adler-32
  for (uint8_t byte : data) {
    a = (a + byte) % 65521;
    b = (b + a) % 65521;
  }
  put_u32_be(out, (b << 16) | a);
  return out;
}

// A PNG of one IHDR, optional extra chunks before the image data, and one IDAT of `scanlines`
// (each row already starting with its filter byte).
Bytes make_png(uint32_t width, uint32_t height, uint8_t bit_depth, uint8_t colour_type,
               const Bytes& scanlines,
               const std::vector<std::pair<std::string, Bytes>>& extra = {}) {
  Bytes png = kPngSignature;
  put_png_chunk(png, "IHDR", ihdr_data(width, height, bit_depth, colour_type));
  for (const auto& [type, data] : extra) put_png_chunk(png, type.c_str(), data);
  put_png_chunk(png, "IDAT", zlib_stored(scanlines));
  put_png_chunk(png, "IEND", {});
  return png;
}

// Offset of the first chunk of `type` (its length field) in a PNG, or 0.
size_t find_chunk(const Bytes& png, const char type[4]) {
  size_t pos = 8;
  while (pos + 12 <= png.size()) {
    const uint32_t length =
        (uint32_t(png[pos]) << 24) | (png[pos + 1] << 16) | (png[pos + 2] << 8) | png[pos + 3];
    if (std::memcmp(png.data() + pos + 4, type, 4) == 0) return pos;
    pos += 12 + length;
  }
  return 0;
}

Image8 test_pattern(int width, int height, int channels) {
  Image8 image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.resize(size_t(width) * height * channels);
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] = static_cast<uint8_t>((i * 37 + i / 7) & 0xFF);
  }
  return image;
}

Bytes read_all(const std::string& path) {
  return read_file(path, 1u << 30);
}

std::vector<std::string> folder_entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

float f32_le_at(const Bytes& bytes, size_t offset) {
  uint32_t bits = 0;
  for (int i = 0; i < 4; ++i) bits |= uint32_t(bytes[offset + i]) << (8 * i);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// ---------------------------------------------------------------------------------------------
// TGA: reference decodes

TEST(TgaAssets, EveryConformanceFileMatchesItsReferenceDecode) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const std::string dir = test::shared_path("assets/tga_orientation_rle");
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".tga") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const Image8 tga = load_image(entry.path().string(), Limits{});
    const Image8 png = load_image(dir + "/expected/" + name + ".png", Limits{});
    ASSERT_EQ(tga.width, png.width);
    ASSERT_EQ(tga.height, png.height);
    ASSERT_EQ(tga.channels, png.channels);
    ASSERT_EQ(tga.pixels.size(), png.pixels.size());
    size_t mismatches = 0;
    for (size_t i = 0; i < tga.pixels.size(); ++i) mismatches += tga.pixels[i] != png.pixels[i];
    EXPECT_EQ(mismatches, 0u);
    ++checked;
  }
  EXPECT_EQ(checked, 9);
}

TEST(TgaAssets, ChannelCountsFollowThePixelDepth) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const std::string dir = test::shared_path("assets/tga_orientation_rle/");
  EXPECT_EQ(load_image(dir + "ubw8.tga", Limits{}).channels, 1);
  EXPECT_EQ(load_image(dir + "cbw8.tga", Limits{}).channels, 1);
  EXPECT_EQ(load_image(dir + "utc24.tga", Limits{}).channels, 3);
  EXPECT_EQ(load_image(dir + "ctc24.tga", Limits{}).channels, 3);
  EXPECT_EQ(load_image(dir + "utc32.tga", Limits{}).channels, 4);
  EXPECT_EQ(load_image(dir + "top_right.tga", Limits{}).channels, 4);
}

TEST(TgaAssets, RawAndRleVersionsOfOnePictureAgree) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const std::string dir = test::shared_path("assets/tga_orientation_rle/");
  EXPECT_EQ(load_image(dir + "utc24.tga", Limits{}).pixels,
            load_image(dir + "ctc24.tga", Limits{}).pixels);
  EXPECT_EQ(load_image(dir + "ubw8.tga", Limits{}).pixels,
            load_image(dir + "cbw8.tga", Limits{}).pixels);
}

TEST(TgaAssets, TinyrendererTexturesDecode) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const Image8 diffuse = load_image(
      test::shared_path("assets/tinyrenderer_african_head/african_head_diffuse.tga"), Limits{});
  EXPECT_EQ(diffuse.width, 1024);
  EXPECT_EQ(diffuse.height, 1024);
  EXPECT_EQ(diffuse.channels, 3);
}

TEST(TgaAssets, TruncatedRealFileIsAnError) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  // utc32 is raw 128x128x4 pixels (65536 bytes) after the 18-byte header; the TGA 2.0 extension
  // area and footer follow, so only cuts inside the header or pixels are truncations.
  const std::string path = test::shared_path("assets/tga_orientation_rle/utc32.tga");
  const Bytes bytes = read_all(path);
  for (size_t keep : {size_t{0}, size_t{17}, size_t{18}, size_t{1000}, size_t{18 + 65535}}) {
    expect_input_error([&] { decode_tga(bytes.data(), keep, path, Limits{}); }, path,
                       "kept " + std::to_string(keep));
  }
}

// ---------------------------------------------------------------------------------------------
// TGA: synthetic files with hand-computed decodes

TEST(TgaSynthetic, GreyUncompressedUnderEachOrigin) {
  // File order: first stored row 10 20, second 30 40.
  const Bytes stored = {10, 20, 30, 40};
  TgaSpec s;
  s.image_type = 3;
  s.pixel_bits = 8;
  s.width = 2;
  s.height = 2;
  s.descriptor = 0x00;  // bottom-left: the first stored row is the bottom one
  expect_image(decode_tga_bytes(make_tga(s, stored)), 2, 2, 1, {30, 40, 10, 20});
  s.descriptor = 0x10;  // bottom-right
  expect_image(decode_tga_bytes(make_tga(s, stored)), 2, 2, 1, {40, 30, 20, 10});
  s.descriptor = 0x20;  // top-left
  expect_image(decode_tga_bytes(make_tga(s, stored)), 2, 2, 1, {10, 20, 30, 40});
  s.descriptor = 0x30;  // top-right
  expect_image(decode_tga_bytes(make_tga(s, stored)), 2, 2, 1, {20, 10, 40, 30});
}

TEST(TgaSynthetic, GreyRlePacketsCrossScanlinesUnderEachOrigin) {
  // 3x2, stream 1 2 2 | 2 2 3: a raw packet (1), a run of four 2s across the row boundary, a raw
  // packet (3).
  const Bytes packets = {0x00, 1, 0x83, 2, 0x00, 3};
  TgaSpec s;
  s.image_type = 11;
  s.pixel_bits = 8;
  s.width = 3;
  s.height = 2;
  s.descriptor = 0x20;
  expect_image(decode_tga_bytes(make_tga(s, packets)), 3, 2, 1, {1, 2, 2, 2, 2, 3});
  s.descriptor = 0x30;
  expect_image(decode_tga_bytes(make_tga(s, packets)), 3, 2, 1, {2, 2, 1, 3, 2, 2});
  s.descriptor = 0x00;
  expect_image(decode_tga_bytes(make_tga(s, packets)), 3, 2, 1, {2, 2, 3, 1, 2, 2});
  s.descriptor = 0x10;
  expect_image(decode_tga_bytes(make_tga(s, packets)), 3, 2, 1, {3, 2, 2, 2, 2, 1});
}

TEST(TgaSynthetic, Truecolour24IsBgrOnDisk) {
  TgaSpec s;
  s.width = 2;
  s.height = 1;
  s.pixel_bits = 24;
  s.descriptor = 0x20;
  const Bytes stored = {1, 2, 3, 4, 5, 6};  // B G R, B G R
  expect_image(decode_tga_bytes(make_tga(s, stored)), 2, 1, 3, {3, 2, 1, 6, 5, 4});
  s.descriptor = 0x30;
  expect_image(decode_tga_bytes(make_tga(s, stored)), 2, 1, 3, {6, 5, 4, 3, 2, 1});
}

TEST(TgaSynthetic, Truecolour24Rle) {
  TgaSpec s;
  s.image_type = 10;
  s.width = 2;
  s.height = 2;
  s.pixel_bits = 24;
  s.descriptor = 0x00;
  // Run of three (B,G,R) = (1,2,3), then one raw pixel (7,8,9): stored rows [a a] [a b].
  const Bytes packets = {0x82, 1, 2, 3, 0x00, 7, 8, 9};
  expect_image(decode_tga_bytes(make_tga(s, packets)), 2, 2, 3,
               {3, 2, 1, 9, 8, 7, 3, 2, 1, 3, 2, 1});
}

TEST(TgaSynthetic, Truecolour32KeepsAlpha) {
  TgaSpec s;
  s.width = 1;
  s.height = 2;
  s.pixel_bits = 32;
  s.descriptor = 0x08;  // 8 alpha bits, bottom-left
  const Bytes stored = {1, 2, 3, 4, 5, 6, 7, 8};
  expect_image(decode_tga_bytes(make_tga(s, stored)), 1, 2, 4, {7, 6, 5, 8, 3, 2, 1, 4});
  s.image_type = 10;
  s.descriptor = 0x28;
  expect_image(decode_tga_bytes(make_tga(s, {0x81, 1, 2, 3, 4})), 1, 2, 4,
               {3, 2, 1, 4, 3, 2, 1, 4});
}

TEST(TgaSynthetic, SixteenBitExpandsFiveBitChannels) {
  // A1R5G5B5 little-endian: pure red, pure green with the alpha bit, blue 16 (-> 132 by bit
  // replication: 16 << 3 | 16 >> 2), white without the alpha bit.
  Bytes stored;
  for (unsigned v : {0x7C00u, 0x83E0u, 0x0010u, 0x7FFFu}) put_u16(stored, v);
  TgaSpec s;
  s.width = 4;
  s.height = 1;
  s.pixel_bits = 16;
  s.descriptor = 0x20;  // no attribute bits: the top bit is ignored, 3 channels
  expect_image(decode_tga_bytes(make_tga(s, stored)), 4, 1, 3,
               {255, 0, 0, 0, 255, 0, 0, 0, 132, 255, 255, 255});
  s.descriptor = 0x21;  // one attribute bit: alpha from the top bit, 4 channels
  expect_image(decode_tga_bytes(make_tga(s, stored)), 4, 1, 4,
               {255, 0, 0, 0, 0, 255, 0, 255, 0, 0, 132, 0, 255, 255, 255, 0});
  s.pixel_bits = 15;
  s.descriptor = 0x20;
  expect_image(decode_tga_bytes(make_tga(s, stored)), 4, 1, 3,
               {255, 0, 0, 0, 255, 0, 0, 0, 132, 255, 255, 255});
  s.pixel_bits = 16;
  s.image_type = 10;
  Bytes packets = {0x83};
  put_u16(packets, 0x001F);  // a run of four pure blues
  expect_image(decode_tga_bytes(make_tga(s, packets)), 4, 1, 3,
               {0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 255});
}

TEST(TgaSynthetic, ColourMapped24BitMapWithFirstEntryOffset) {
  // Map entries 2, 3, 4 (first entry index 2): red, green, blue, stored BGR.
  const Bytes map = {0, 0, 255, 0, 255, 0, 255, 0, 0};
  TgaSpec s;
  s.colour_map_type = 1;
  s.image_type = 1;
  s.map_first = 2;
  s.map_length = 3;
  s.map_bits = 24;
  s.width = 3;
  s.height = 1;
  s.pixel_bits = 8;
  s.descriptor = 0x20;
  expect_image(decode_tga_bytes(make_tga(s, {4, 2, 3}, map)), 3, 1, 3,
               {0, 0, 255, 255, 0, 0, 0, 255, 0});
  // RLE (type 9): a run of two index 3, then a raw index 4.
  s.image_type = 9;
  expect_image(decode_tga_bytes(make_tga(s, {0x81, 3, 0x00, 4}, map)), 3, 1, 3,
               {0, 255, 0, 0, 255, 0, 0, 0, 255});
  // Indices outside 2..4 are an error, never black.
  s.image_type = 1;
  expect_tga_error(make_tga(s, {2, 1, 3}, map), "index below the first entry");
  expect_tga_error(make_tga(s, {2, 5, 3}, map), "index past the last entry");
  s.image_type = 9;
  expect_tga_error(make_tga(s, {0x82, 9}, map), "RLE run of a bad index");
}

TEST(TgaSynthetic, ColourMapped16BitMapAndIndices) {
  Bytes map;
  for (unsigned v : {0x7C00u, 0x83E0u}) put_u16(map, v);
  TgaSpec s;
  s.colour_map_type = 1;
  s.image_type = 1;
  s.map_length = 2;
  s.map_bits = 16;
  s.width = 2;
  s.height = 2;
  s.pixel_bits = 16;  // 16-bit indices
  s.descriptor = 0x00;
  Bytes indices;
  for (unsigned v : {0u, 1u, 1u, 1u}) put_u16(indices, v);
  expect_image(decode_tga_bytes(make_tga(s, indices, map)), 2, 2, 3,
               {0, 255, 0, 0, 255, 0, 255, 0, 0, 0, 255, 0});
  s.descriptor = 0x01;  // the map entries' top bit is alpha
  expect_image(decode_tga_bytes(make_tga(s, indices, map)), 2, 2, 4,
               {0, 255, 0, 255, 0, 255, 0, 255, 255, 0, 0, 0, 0, 255, 0, 255});
}

TEST(TgaSynthetic, ColourMapped32BitMapKeepsAlpha) {
  const Bytes map = {10, 20, 30, 40};
  TgaSpec s;
  s.colour_map_type = 1;
  s.image_type = 1;
  s.map_length = 1;
  s.map_bits = 32;
  s.width = 1;
  s.height = 1;
  s.pixel_bits = 8;
  s.descriptor = 0x28;
  expect_image(decode_tga_bytes(make_tga(s, {0}, map)), 1, 1, 4, {30, 20, 10, 40});
}

TEST(TgaSynthetic, IdFieldAndUnusedColourMapAreSkipped) {
  TgaSpec s;
  s.id_length = 5;
  s.colour_map_type = 1;  // a truecolour image may still carry a map; it is not used
  s.map_length = 2;
  s.map_bits = 24;
  s.width = 1;
  s.height = 1;
  s.pixel_bits = 24;
  const Bytes map = {9, 9, 9, 9, 9, 9};
  expect_image(decode_tga_bytes(make_tga(s, {1, 2, 3}, map)), 1, 1, 3, {3, 2, 1});
}

TEST(TgaSynthetic, DataAfterThePixelsIsIgnored) {
  TgaSpec s;
  s.width = 1;
  s.height = 1;
  Bytes bytes = make_tga(s, {1, 2, 3});
  const std::string footer = "TRUEVISION-XFILE.";
  bytes.insert(bytes.end(), 8, 0);
  bytes.insert(bytes.end(), footer.begin(), footer.end());
  bytes.push_back(0);
  expect_image(decode_tga_bytes(bytes), 1, 1, 3, {3, 2, 1});
}

// ---------------------------------------------------------------------------------------------
// TGA: strictness

TEST(TgaStrict, EveryTruncationIsAnError) {
  TgaSpec raw;
  raw.id_length = 3;
  raw.width = 3;
  raw.height = 2;
  raw.pixel_bits = 24;
  TgaSpec rle = raw;
  rle.image_type = 10;
  TgaSpec mapped;
  mapped.colour_map_type = 1;
  mapped.image_type = 9;
  mapped.map_length = 2;
  mapped.map_bits = 24;
  mapped.width = 4;
  mapped.height = 1;
  mapped.pixel_bits = 8;
  const std::vector<Bytes> files = {
      make_tga(raw, Bytes(18, 7)),
      make_tga(rle, {0x82, 1, 2, 3, 0x01, 4, 5, 6, 7, 8, 9, 0x80, 1, 1, 1}),
      make_tga(mapped, {0x00, 1, 0x82, 0}, {1, 2, 3, 4, 5, 6}),
  };
  for (size_t f = 0; f < files.size(); ++f) {
    const Bytes& full = files[f];
    ASSERT_NO_THROW(decode_tga_bytes(full)) << "file " << f;
    for (size_t keep = 0; keep < full.size(); ++keep) {
      const Bytes cut(full.begin(), full.begin() + keep);
      expect_tga_error(cut, "file " + std::to_string(f) + " cut to " + std::to_string(keep));
    }
  }
}

TEST(TgaStrict, RlePacketPastTheLastPixelIsAnError) {
  TgaSpec s;
  s.image_type = 11;
  s.pixel_bits = 8;
  s.width = 2;
  s.height = 1;
  expect_tga_error(make_tga(s, {0x82, 5}), "run of 3 into 2 pixels");
  expect_tga_error(make_tga(s, {0x02, 5, 6, 7}), "raw packet of 3 into 2 pixels");
}

TEST(TgaStrict, BadDimensionsAreErrors) {
  TgaSpec s;
  s.image_type = 3;
  s.pixel_bits = 8;
  s.width = 0;
  s.height = 4;
  expect_tga_error(make_tga(s, Bytes(16, 0)), "width 0");
  s.width = 4;
  s.height = 0;
  expect_tga_error(make_tga(s, Bytes(16, 0)), "height 0");
  // Over the default limit of 16384, with a header that claims more than the file holds.
  s.width = 20000;
  s.height = 1;
  expect_tga_error(make_tga(s, Bytes(20000, 0)), "width 20000");
  // Over a lowered limit, with all the data present.
  Limits small;
  small.max_texture_dimension = 4;
  s.width = 5;
  s.height = 1;
  expect_tga_error(make_tga(s, Bytes(5, 0)), "width 5 over limit 4", small);
  s.width = 4;
  EXPECT_NO_THROW(decode_tga(make_tga(s, Bytes(4, 0)).data(), 22, "test.tga", small));
  // Over the decoded-bytes limit.
  Limits tiny_memory;
  tiny_memory.max_texture_bytes_total = 3;
  expect_tga_error(make_tga(s, Bytes(4, 0)), "4 bytes over a 3-byte budget", tiny_memory);
}

TEST(TgaStrict, ClaimedSizeBeyondTheDataFailsBeforeAllocating) {
  // 16384x16384 RLE grey from a 30-byte file: refused up front, not after a 256 MiB buffer.
  TgaSpec s;
  s.image_type = 11;
  s.pixel_bits = 8;
  s.width = 16384;
  s.height = 16384;
  expect_tga_error(make_tga(s, {0xFF, 0, 0xFF, 0, 0xFF, 0}), "RLE bomb");
}

TEST(TgaStrict, BadHeaderFieldsAreErrors) {
  const Bytes pixel = {1, 2, 3};
  TgaSpec good;
  ASSERT_NO_THROW(decode_tga_bytes(make_tga(good, pixel)));

  TgaSpec s = good;
  s.image_type = 0;
  expect_tga_error(make_tga(s, pixel), "type 0 (no image)");
  for (uint8_t type : {4, 8, 12, 32, 255}) {
    s.image_type = type;
    expect_tga_error(make_tga(s, pixel), "image type " + std::to_string(type));
  }
  s = good;
  s.colour_map_type = 2;
  expect_tga_error(make_tga(s, pixel), "colour map type 2");
  s = good;
  s.image_type = 1;  // colour-mapped without a map
  s.pixel_bits = 8;
  expect_tga_error(make_tga(s, {0}), "mapped image, map type 0");
  s.colour_map_type = 1;
  s.map_length = 0;
  s.map_bits = 24;
  expect_tga_error(make_tga(s, {0}), "empty colour map");
  s.map_length = 1;
  s.map_bits = 12;
  expect_tga_error(make_tga(s, {0}, {0, 0}), "12-bit map entries");
  s.map_bits = 24;
  s.pixel_bits = 24;
  expect_tga_error(make_tga(s, {0, 0, 0}, {0, 0, 0}), "24-bit colour-map indices");
  for (uint8_t bits : {0, 1, 8, 12, 17, 31, 33, 64}) {
    s = good;
    s.pixel_bits = bits;
    expect_tga_error(make_tga(s, Bytes(8, 0)), "truecolour " + std::to_string(bits) + " bits");
  }
  for (uint8_t bits : {1, 16, 24, 32}) {
    s = good;
    s.image_type = 3;
    s.pixel_bits = bits;
    expect_tga_error(make_tga(s, Bytes(4, 0)), "grey " + std::to_string(bits) + " bits");
  }
  s = good;
  s.descriptor = 0x40;
  expect_tga_error(make_tga(s, pixel), "interleaved");
  s.descriptor = 0x09;
  expect_tga_error(make_tga(s, pixel), "9 alpha bits");
  Bytes long_id = make_tga(good, pixel);
  long_id[0] = 200;  // an ID field longer than the rest of the file
  expect_tga_error(long_id, "ID field past the end");
}

TEST(TgaStrict, LoadImageNamesTheFile) {
  const std::string dir = test::scratch_dir("TgaStrict_LoadImageNamesTheFile");
  const std::string path = dir + "/broken.tga";
  TgaSpec s;
  s.width = 2;
  s.height = 2;
  write_file_atomically(path, make_tga(s, {1, 2, 3}));
  try {
    load_image(path, Limits{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": truncated TGA", 0), 0u) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// PNG

TEST(Png, WriteThenDecodeRoundTripsEveryChannelCount) {
  const std::string dir = test::scratch_dir("Png_WriteThenDecodeRoundTrips");
  for (int channels = 1; channels <= 4; ++channels) {
    SCOPED_TRACE(channels);
    const Image8 image = test_pattern(7, 5, channels);
    const std::string path = dir + "/c" + std::to_string(channels) + ".png";
    write_png(path, image);
    const Image8 back = load_image(path, Limits{});
    expect_image(back, 7, 5, channels, image.pixels);
  }
  EXPECT_EQ(folder_entries(dir).size(), 4u);  // no temporaries left behind
}

// A PNG file larger than libspng's 16 MB chunk cache decodes (it was refused as "cannot set up
// the decoder": the chunk limit was the file's size, which spng allows no larger than the cache).
TEST(Png, FilesOverSixteenMegabytesDecode) {
  const Image8 image = test_pattern(4096, 1400, 3);  // 17.2 MB of pixels, stored uncompressed
  const std::vector<uint8_t> png = encode_png("big.png", image, 0);
  ASSERT_GT(png.size(), 16u << 20);
  const Image8 back = decode_png(png.data(), png.size(), "big.png", Limits{}, UINT64_MAX);
  expect_image(back, 4096, 1400, 3, image.pixels);
}

TEST(Png, ReferenceAssetsDecode) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const Image8 spot = load_image(test::shared_path("assets/spot/spot_texture.png"), Limits{});
  EXPECT_EQ(spot.width, 1024);
  EXPECT_EQ(spot.height, 1024);
  const Image8 grey =
      load_image(test::shared_path("assets/tga_orientation_rle/expected/ubw8.tga.png"), Limits{});
  EXPECT_EQ(grey.channels, 1);
  EXPECT_EQ(grey.pixels.size(), 128u * 128u);
}

class PngCorruption : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: CTest runs these in parallel processes.
    const std::string dir =
        test::scratch_dir(std::string("PngCorruption_") +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    write_png(dir + "/good.png", test_pattern(8, 8, 3));
    png_ = read_all(dir + "/good.png");
    ASSERT_NO_THROW(decode(png_));
  }
  static Image8 decode(const Bytes& png) {
    return decode_png(png.data(), png.size(), "test.png", Limits{});
  }
  static void expect_error(const Bytes& png, const std::string& context) {
    expect_input_error([&] { decode(png); }, "test.png", context);
  }
  Bytes png_;
};

TEST_F(PngCorruption, FlippedIdatByteIsACrcError) {
  const size_t idat = find_chunk(png_, "IDAT");
  ASSERT_NE(idat, 0u);
  Bytes bad = png_;
  bad[idat + 8] ^= 0x01;  // first data byte of the chunk
  expect_error(bad, "IDAT data byte flipped");
  bad = png_;
  bad[idat + 8 + 2] ^= 0x80;
  expect_error(bad, "IDAT data byte 2 flipped");
}

TEST_F(PngCorruption, FlippedIhdrOrIendCrcIsAnError) {
  Bytes bad = png_;
  bad[8 + 8 + 13] ^= 0x01;  // IHDR's CRC
  expect_error(bad, "IHDR CRC");
  const size_t iend = find_chunk(png_, "IEND");
  ASSERT_NE(iend, 0u);
  bad = png_;
  bad[iend + 8] ^= 0x01;  // IEND's CRC: after the image data, still checked
  expect_error(bad, "IEND CRC");
}

TEST_F(PngCorruption, AncillaryChunkWithBadCrcIsAnError) {
  // Insert a tEXt chunk after IHDR: valid, it decodes; with its CRC broken, it is an error.
  const size_t after_ihdr = 8 + 12 + 13;
  Bytes chunk;
  const char text[] = "Comment\0hello";  // keyword, NUL, text
  put_png_chunk(chunk, "tEXt", Bytes(text, text + sizeof text - 1));
  Bytes with_text = png_;
  with_text.insert(with_text.begin() + after_ihdr, chunk.begin(), chunk.end());
  EXPECT_NO_THROW(decode(with_text));
  with_text[after_ihdr + chunk.size() - 1] ^= 0x01;
  expect_error(with_text, "tEXt CRC");
}

TEST_F(PngCorruption, EveryTruncationIsAnError) {
  for (size_t keep = 0; keep < png_.size(); ++keep) {
    expect_error(Bytes(png_.begin(), png_.begin() + keep), "cut to " + std::to_string(keep));
  }
}

TEST(PngFormats, EachColourTypeDecodesToEightBitChannels) {
  auto decode = [](const Bytes& png) {
    return decode_png(png.data(), png.size(), "test.png", Limits{});
  };
  // 8-bit grey, grey+alpha, RGB, RGBA keep their channel counts.
  expect_image(decode(make_png(2, 1, 8, 0, {0, 7, 9})), 2, 1, 1, {7, 9});
  expect_image(decode(make_png(1, 1, 8, 4, {0, 7, 9})), 1, 1, 2, {7, 9});
  expect_image(decode(make_png(1, 1, 8, 2, {0, 1, 2, 3})), 1, 1, 3, {1, 2, 3});
  expect_image(decode(make_png(1, 1, 8, 6, {0, 1, 2, 3, 4})), 1, 1, 4, {1, 2, 3, 4});
  // 1-bit grey widens to 0/255.
  expect_image(decode(make_png(3, 1, 1, 0, {0, 0b10100000})), 3, 1, 1, {255, 0, 255});
  // 16-bit grey and RGB scale to 8 bits (0xFFFF -> 255, 0 -> 0) as RGB.
  expect_image(decode(make_png(2, 1, 16, 0, {0, 0xFF, 0xFF, 0, 0})), 2, 1, 3,
               {255, 255, 255, 0, 0, 0});
  expect_image(decode(make_png(1, 1, 16, 6, {0, 0xFF, 0xFF, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF})), 1, 1,
               4, {255, 0, 255, 255});
  // A palette with tRNS becomes RGBA; without tRNS, opaque RGBA.
  const Bytes plte = {255, 0, 0, 0, 255, 0};
  expect_image(decode(make_png(2, 1, 8, 3, {0, 1, 0}, {{"PLTE", plte}, {"tRNS", {128}}})), 2, 1, 4,
               {0, 255, 0, 255, 255, 0, 0, 128});
  expect_image(decode(make_png(2, 1, 8, 3, {0, 1, 0}, {{"PLTE", plte}})), 2, 1, 4,
               {0, 255, 0, 255, 255, 0, 0, 255});
  // RGB with a tRNS colour key: the key colour becomes transparent.
  Bytes key;
  for (unsigned v : {1u, 2u, 3u}) {
    key.push_back(0);
    key.push_back(static_cast<uint8_t>(v));
  }
  expect_image(decode(make_png(2, 1, 8, 2, {0, 1, 2, 3, 4, 5, 6}, {{"tRNS", key}})), 2, 1, 4,
               {1, 2, 3, 0, 4, 5, 6, 255});
}

TEST(PngLimits, DecompressionBombIsRefusedBeforeDecoding) {
  // IHDR claims 16000x16000 RGB; the IDAT holds an empty zlib stream.
  Bytes png = kPngSignature;
  put_png_chunk(png, "IHDR", ihdr_data(16000, 16000, 8, 2));
  put_png_chunk(png, "IDAT", {0x78, 0x9C, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
  put_png_chunk(png, "IEND", {});
  Limits small;
  small.max_texture_bytes_total = 1u << 20;
  try {
    decode_png(png.data(), png.size(), "bomb.png", small);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("over the texture memory limit"), std::string::npos)
        << e.what();
  }
  // Under the default 4 GiB budget it fits, but 63 bytes cannot hold 768 MB of scanlines.
  try {
    decode_png(png.data(), png.size(), "bomb.png", Limits{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hold"), std::string::npos) << e.what();
  }
}

TEST(PngLimits, DimensionsOverTheLimitOrZeroAreErrors) {
  for (const auto& [w, h] :
       std::vector<std::pair<uint32_t, uint32_t>>{{20000, 1}, {1, 20000}, {0, 1}, {1, 0}}) {
    Bytes png = kPngSignature;
    put_png_chunk(png, "IHDR", ihdr_data(w, h, 8, 0));
    put_png_chunk(png, "IDAT", {0x78, 0x9C, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
    put_png_chunk(png, "IEND", {});
    expect_input_error([&] { decode_png(png.data(), png.size(), "big.png", Limits{}); }, "big.png",
                       std::to_string(w) + "x" + std::to_string(h));
  }
  Limits small;
  small.max_texture_dimension = 4;
  const Image8 image = test_pattern(5, 2, 3);
  const std::string dir = test::scratch_dir("PngLimits_Dimensions");
  write_png(dir + "/five.png", image);
  const Bytes bytes = read_all(dir + "/five.png");
  expect_input_error([&] { decode_png(bytes.data(), bytes.size(), "five.png", small); }, "five.png",
                     "5 wide over a limit of 4");
}

// ---------------------------------------------------------------------------------------------
// JPEG and BMP through stb_image

TEST(Stb, AfricanHeadJpegIs512Square) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const std::string path =
      test::shared_path("assets/tinyrenderer_african_head/african_head_SSS.jpg");
  const Image8 image = load_image(path, Limits{});
  EXPECT_EQ(image.width, 512);
  EXPECT_EQ(image.height, 512);
  EXPECT_EQ(image.channels, 3);
  EXPECT_EQ(image.pixels.size(), 512u * 512u * 3u);
  Limits small;
  small.max_texture_dimension = 256;
  expect_input_error([&] { load_image(path, small); }, path, "512 over a limit of 256");
  Limits tiny_memory;
  tiny_memory.max_texture_bytes_total = 1000;
  expect_input_error([&] { load_image(path, tiny_memory); }, path, "over the memory limit");
}

TEST(Stb, TruncatedJpegHeaderIsAnError) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  const Bytes bytes =
      read_all(test::shared_path("assets/tinyrenderer_african_head/african_head_SSS.jpg"));
  for (size_t keep : {size_t{2}, size_t{3}, size_t{20}, size_t{100}}) {
    expect_input_error([&] { decode_stb(bytes.data(), keep, "cut.jpg", Limits{}); }, "cut.jpg",
                       "cut to " + std::to_string(keep));
  }
}

TEST(Stb, OversizedHuffmanTableIsRefusedBeforeStbSeesIt) {
  // stb_image 2.27 overruns its tables when a DHT's 16 counts sum past 256; decode_stb checks
  // them first. Set every count of the first DHT to 255 (4080 codes).
  FACET_REQUIRE_ASSETS_OR_SKIP();
  Bytes bytes =
      read_all(test::shared_path("assets/tinyrenderer_african_head/african_head_SSS.jpg"));
  size_t dht = 0;
  for (size_t i = 2; i + 1 < bytes.size(); ++i) {
    if (bytes[i] == 0xFF && bytes[i + 1] == 0xC4) {
      dht = i;
      break;
    }
  }
  ASSERT_NE(dht, 0u);
  for (size_t i = dht + 5; i < dht + 21; ++i) bytes[i] = 0xFF;
  try {
    decode_stb(bytes.data(), bytes.size(), "bad.jpg", Limits{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Huffman"), std::string::npos) << e.what();
  }
  // The same table cut off by the end of the file: the missing bytes read as 0 and the counts
  // present are still too many.
  bytes.resize(dht + 21);
  expect_input_error([&] { decode_stb(bytes.data(), bytes.size(), "cut.jpg", Limits{}); },
                     "cut.jpg", "cut inside the DHT");
}

// 2x2, 24-bit BGR, rows bottom first, each row padded to 4 bytes.
Bytes bmp_2x2() {
  Bytes bmp = {'B', 'M'};
  const uint32_t data_offset = 14 + 40;
  const Bytes rows = {/* bottom */ 1, 2, 3, 4,  5,  6,  0, 0,
                      /* top */ 7,    8, 9, 10, 11, 12, 0, 0};
  put_u32_le(bmp, data_offset + static_cast<uint32_t>(rows.size()));
  put_u32_le(bmp, 0);
  put_u32_le(bmp, data_offset);
  put_u32_le(bmp, 40);  // BITMAPINFOHEADER
  put_u32_le(bmp, 2);
  put_u32_le(bmp, 2);
  put_u16(bmp, 1);                                 // planes
  put_u16(bmp, 24);                                // bits per pixel
  for (int i = 0; i < 6; ++i) put_u32_le(bmp, 0);  // BI_RGB, sizes, resolution, palette
  bmp.insert(bmp.end(), rows.begin(), rows.end());
  return bmp;
}

TEST(Stb, Bmp24BitBottomUpWithRowPadding) {
  const std::string dir = test::scratch_dir("Stb_Bmp");
  write_file_atomically(dir + "/tiny.bmp", bmp_2x2());
  expect_image(load_image(dir + "/tiny.bmp", Limits{}), 2, 2, 3,
               {9, 8, 7, 12, 11, 10, 3, 2, 1, 6, 5, 4});
}

// Issue 15: the decoders share one size check, so a 2x2 RGB image over each texture limit has
// the same message as a TGA, a PNG and a BMP (stb).
TEST(ImageSize, EveryDecoderGivesTheSameMessage) {
  TgaSpec tga;
  tga.width = 2;
  tga.height = 2;
  const std::vector<std::pair<std::string, Bytes>> files = {
      {"t.tga", make_tga(tga, Bytes(12, 0))},
      {"t.png", make_png(2, 2, 8, 2, Bytes(14, 0))},
      {"t.bmp", bmp_2x2()}};
  Limits small_side;
  small_side.max_texture_dimension = 1;
  Limits small_memory;
  small_memory.max_texture_bytes_total = 11;
  const std::string dir = test::scratch_dir("ImageSize_SameMessage");
  for (const auto& [name, bytes] : files) {
    const std::string path = dir + "/" + name;
    write_file_atomically(path, bytes);
    auto limit_error = [&](const Limits& limits, uint64_t max_texels) -> std::string {
      try {
        load_image(path, limits, max_texels);
      } catch (const LimitError& e) {
        return e.what();
      }
      return "(no LimitError)";
    };
    EXPECT_EQ(limit_error(small_side, UINT64_MAX),
              path + ": image is 2x2, over the texture size limit of 1");
    EXPECT_EQ(
        limit_error(small_memory, UINT64_MAX),
        path + ": image is 2x2 at 3 bytes a pixel, over the texture memory limit of 11 bytes");
    EXPECT_EQ(
        limit_error(Limits{}, 3),
        path + ": image is 2x2: more pixels than the texture memory limit leaves room for (3)");
    EXPECT_NO_THROW(load_image(path, Limits{}, 4));
  }
}

// ---------------------------------------------------------------------------------------------
// load_image dispatch and read_file

TEST(LoadImage, UnknownFormatAndMissingFileAreErrors) {
  const std::string dir = test::scratch_dir("LoadImage_Unknown");
  write_file_atomically(dir + "/notes.txt", {'h', 'i'});
  expect_input_error([&] { load_image(dir + "/notes.txt", Limits{}); }, dir + "/notes.txt",
                     "text file");
  try {
    load_image(dir + "/missing.png", Limits{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir + "/missing.png: cannot open", 0), 0u) << e.what();
  }
  // A PNG named .tga is still a PNG: magic bytes win over the extension.
  write_png(dir + "/actually_png.tga", test_pattern(2, 2, 3));
  EXPECT_EQ(load_image(dir + "/actually_png.tga", Limits{}).channels, 3);
  // Upper-case extensions are TGA too.
  TgaSpec s;
  write_file_atomically(dir + "/UPPER.TGA", make_tga(s, {1, 2, 3}));
  expect_image(load_image(dir + "/UPPER.TGA", Limits{}), 1, 1, 3, {3, 2, 1});
}

TEST(ReadFile, RefusesFilesOverTheLimit) {
  const std::string dir = test::scratch_dir("ReadFile_Limit");
  const std::string path = dir + "/ten.bin";
  write_file_atomically(path, Bytes(10, 'x'));
  EXPECT_EQ(read_file(path, 10).size(), 10u);
  try {
    read_file(path, 9);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": file too large", 0), 0u) << e.what();
  }
  Limits limits;
  limits.max_file_bytes = 9;
  expect_input_error([&] { load_image(path, limits); }, path, "load_image under the limit");
  expect_input_error([&] { read_file(dir, 100); }, dir, "a folder");
  write_file_atomically(dir + "/empty.bin", {});
  EXPECT_TRUE(read_file(dir + "/empty.bin", 0).empty());
}

// ---------------------------------------------------------------------------------------------
// Float images

TEST(FloatImage, NpyHeaderAndDataRowsTopFirst) {
  const std::string dir = test::scratch_dir("FloatImage_Npy");
  const float grey[] = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f};  // 3 wide, 2 high
  write_float_image(dir + "/grey.npy", 3, 2, 1, grey);
  Bytes bytes = read_all(dir + "/grey.npy");
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 6), "\x93NUMPY");
  EXPECT_EQ(bytes[6], 1);
  EXPECT_EQ(bytes[7], 0);
  const size_t header_len = bytes[8] | (bytes[9] << 8);
  const size_t data_at = 10 + header_len;
  EXPECT_EQ(data_at % 64, 0u);
  ASSERT_EQ(bytes.size(), data_at + 6 * 4);
  const std::string header(bytes.begin() + 10, bytes.begin() + data_at);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 0), 0u)
      << header;
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f32_le_at(bytes, data_at + 4 * i), grey[i]);

  std::vector<float> rgb(2 * 2 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.5f * float(i);
  write_float_image(dir + "/rgb.npy", 2, 2, 3, rgb.data());
  bytes = read_all(dir + "/rgb.npy");
  const size_t rgb_header_len = bytes[8] | (bytes[9] << 8);
  const std::string rgb_header(bytes.begin() + 10, bytes.begin() + 10 + rgb_header_len);
  EXPECT_NE(rgb_header.find("'shape': (2, 2, 3)"), std::string::npos) << rgb_header;
  ASSERT_EQ(bytes.size(), 10 + rgb_header_len + rgb.size() * 4);
  for (size_t i = 0; i < rgb.size(); ++i) {
    EXPECT_EQ(f32_le_at(bytes, 10 + rgb_header_len + 4 * i), rgb[i]);
  }
}

TEST(FloatImage, PfmHeaderAndRowsBottomFirst) {
  const std::string dir = test::scratch_dir("FloatImage_Pfm");
  const float grey[] = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f};  // rows top first: 0 1 2 | 3 4 5
  write_float_image(dir + "/grey.pfm", 3, 2, 1, grey);
  Bytes bytes = read_all(dir + "/grey.pfm");
  const std::string header = "Pf\n3 2\n-1.0\n";
  ASSERT_EQ(bytes.size(), header.size() + 6 * 4);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + header.size()), header);
  const float bottom_first[] = {3.0f, 4.0f, 5.0f, 0.0f, 1.0f, 2.0f};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f32_le_at(bytes, header.size() + 4 * i), bottom_first[i]);

  const float rgb[] = {1, 2, 3, 4, 5, 6};  // 1 wide, 2 high: top (1,2,3), bottom (4,5,6)
  write_float_image(dir + "/rgb.PFM", 1, 2, 3, rgb);
  bytes = read_all(dir + "/rgb.PFM");
  const std::string rgb_header = "PF\n1 2\n-1.0\n";
  ASSERT_EQ(bytes.size(), rgb_header.size() + 6 * 4);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + rgb_header.size()), rgb_header);
  const float rgb_bottom_first[] = {4, 5, 6, 1, 2, 3};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(f32_le_at(bytes, rgb_header.size() + 4 * i), rgb_bottom_first[i]);
  }
}

TEST(FloatImage, OtherExtensionIsAnInputError) {
  const std::string dir = test::scratch_dir("FloatImage_Ext");
  const float one = 1.0f;
  expect_input_error([&] { write_float_image(dir + "/depth.exr", 1, 1, 1, &one); },
                     dir + "/depth.exr", ".exr");
  EXPECT_TRUE(folder_entries(dir).empty());
}

// ---------------------------------------------------------------------------------------------
// Atomic writes

TEST(WriteFileAtomically, WritesReplacesAndLeavesNoTemporary) {
  const std::string dir = test::scratch_dir("WriteFileAtomically_Writes");
  const std::string path = dir + "/out.bin";
  write_file_atomically(path, {1, 2, 3});
  EXPECT_EQ(read_all(path), (Bytes{1, 2, 3}));
  write_file_atomically(path, {4, 5});
  EXPECT_EQ(read_all(path), (Bytes{4, 5}));
  EXPECT_EQ(folder_entries(dir), std::vector<std::string>{"out.bin"});
}

TEST(WriteFileAtomically, MissingFolderFailsCleanly) {
  const std::string dir = test::scratch_dir("WriteFileAtomically_Missing");
  const std::string path = dir + "/no/such/folder/out.png";
  EXPECT_THROW(write_file_atomically(path, {1, 2, 3}), std::runtime_error);
  EXPECT_THROW(write_png(path, test_pattern(2, 2, 3)), std::runtime_error);
  const float one = 1.0f;
  EXPECT_THROW(write_float_image(dir + "/no/such/depth.npy", 1, 1, 1, &one), std::runtime_error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(folder_entries(dir).empty());
}

TEST(WriteFileAtomically, RenameOntoAFolderFailsAndRemovesTheTemporary) {
  const std::string dir = test::scratch_dir("WriteFileAtomically_Folder");
  fs::create_directory(dir + "/taken");
  fs::create_directory(dir + "/taken/inside");  // a non-empty folder cannot be replaced
  EXPECT_THROW(write_file_atomically(dir + "/taken", {1}), std::runtime_error);
  EXPECT_EQ(folder_entries(dir), std::vector<std::string>{"taken"});
}

}  // namespace
}  // namespace facet
