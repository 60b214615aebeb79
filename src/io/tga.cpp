// facet's own TGA decoder (Truevision TGA 2.0): image types 1/2/3 and their RLE forms 9/10/11,
// 8/15/16/24/32-bit pixels, colour maps, both origin bits. Strict: every header field is checked
// and truncated or inconsistent data is an InputError, never a zero-filled or partial image.
#include <algorithm>
#include <cstring>
#include <string>

#include "core/diagnostics.h"
#include "io/image_io.h"

namespace facet {
namespace {

constexpr size_t kHeaderBytes = 18;

// Image descriptor (byte 17) bits, TGA 2.0 spec p. 9.
constexpr uint8_t kAlphaBitsMask = 0x0F;
constexpr uint8_t kRightToLeft = 0x10;
constexpr uint8_t kTopToBottom = 0x20;
constexpr uint8_t kInterleaveMask = 0xC0;  // must be zero in TGA 2.0

struct TgaHeader {
  uint8_t id_length;
  uint8_t colour_map_type;
  uint8_t image_type;
  uint16_t map_first_entry;
  uint16_t map_length;
  uint8_t map_entry_bits;
  uint16_t width;
  uint16_t height;
  uint8_t pixel_bits;
  uint8_t descriptor;
};

uint16_t read_u16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}

// 5-bit channel to 8 bits by bit replication, so 0 -> 0 and 31 -> 255 exactly.
uint8_t expand5(unsigned v) {
  return static_cast<uint8_t>((v << 3) | (v >> 2));
}

// Converts one stored pixel (or colour-map entry) of `bits` bits, little-endian BGR(A), into
// `channels` output bytes in RGB(A) order.
void convert_colour(const uint8_t* src, int bits, int channels, uint8_t* dst) {
  switch (bits) {
    case 8:
      dst[0] = src[0];
      break;
    case 15:
    case 16: {
      // A1R5G5B5, little-endian; the top bit is alpha only when the file says it is (16-bit
      // with one attribute bit), otherwise it is ignored and the pixel is opaque.
      const unsigned v = read_u16(src);
      dst[0] = expand5((v >> 10) & 31);
      dst[1] = expand5((v >> 5) & 31);
      dst[2] = expand5(v & 31);
      if (channels == 4) dst[3] = (v & 0x8000) ? 255 : 0;
      break;
    }
    case 24:
    case 32:
      dst[0] = src[2];
      dst[1] = src[1];
      dst[2] = src[0];
      if (channels == 4) dst[3] = bits == 32 ? src[3] : 255;
      break;
  }
}

// Output channels for stored colours of `bits` bits: 16-bit colours carry alpha only when the
// descriptor declares one attribute bit; 32-bit colours always keep their alpha byte.
int channels_for(int bits, int alpha_bits) {
  if (bits == 8) return 1;
  if (bits == 16 && alpha_bits == 1) return 4;
  if (bits == 32) return 4;
  return 3;
}

bool valid_colour_bits(int bits) {
  return bits == 15 || bits == 16 || bits == 24 || bits == 32;
}

}  // namespace

Image8 decode_tga(const uint8_t* data, size_t size, const std::string& name, const Limits& limits,
                  uint64_t max_texels) {
  if (size < kHeaderBytes) {
    throw InputError(
        name, 0,
        "truncated TGA: " + std::to_string(size) + " bytes, shorter than the 18-byte header");
  }
  TgaHeader h;
  h.id_length = data[0];
  h.colour_map_type = data[1];
  h.image_type = data[2];
  h.map_first_entry = read_u16(data + 3);
  h.map_length = read_u16(data + 5);
  h.map_entry_bits = data[7];
  // data[8..11]: x/y origin of the image on a screen, irrelevant to a texture.
  h.width = read_u16(data + 12);
  h.height = read_u16(data + 14);
  h.pixel_bits = data[16];
  h.descriptor = data[17];

  const bool rle = h.image_type >= 9;
  const int base_type = rle ? h.image_type - 8 : h.image_type;
  if (h.image_type == 0) throw InputError(name, 0, "TGA holds no image data (image type 0)");
  if (base_type < 1 || base_type > 3) {
    throw InputError(name, 0, "unsupported TGA image type " + std::to_string(h.image_type));
  }
  if (h.colour_map_type > 1) {
    throw InputError(name, 0, "bad TGA colour map type " + std::to_string(h.colour_map_type));
  }
  const bool mapped = base_type == 1;
  if (mapped && h.colour_map_type != 1) {
    throw InputError(name, 0, "colour-mapped TGA without a colour map");
  }
  if (h.colour_map_type == 1) {
    if (h.map_length == 0) throw InputError(name, 0, "TGA colour map has 0 entries");
    if (!valid_colour_bits(h.map_entry_bits)) {
      throw InputError(
          name, 0, "bad TGA colour map entry size " + std::to_string(h.map_entry_bits) + " bits");
    }
  }
  if ((h.descriptor & kInterleaveMask) != 0) {
    throw InputError(name, 0, "interleaved TGA (descriptor bits 6-7) is not supported");
  }
  const int alpha_bits = h.descriptor & kAlphaBitsMask;
  if (alpha_bits > 8) {
    throw InputError(name, 0, "bad TGA alpha bit count " + std::to_string(alpha_bits));
  }

  int out_channels = 0;
  switch (base_type) {
    case 1:
      if (h.pixel_bits != 8 && h.pixel_bits != 16) {
        throw InputError(name, 0,
                         "bad TGA colour-map index size " + std::to_string(h.pixel_bits) + " bits");
      }
      out_channels = channels_for(h.map_entry_bits, alpha_bits);
      break;
    case 2:
      if (!valid_colour_bits(h.pixel_bits)) {
        throw InputError(name, 0,
                         "bad TGA truecolour pixel size " + std::to_string(h.pixel_bits) + " bits");
      }
      out_channels = channels_for(h.pixel_bits, alpha_bits);
      break;
    case 3:
      // Grey with alpha is not a TGA 2.0 format; 16-bit grey writers disagree on its meaning.
      if (h.pixel_bits != 8) {
        throw InputError(name, 0,
                         "bad TGA greyscale pixel size " + std::to_string(h.pixel_bits) + " bits");
      }
      out_channels = 1;
      break;
  }

  check_image_size(name, h.width, h.height, out_channels, limits, max_texels);
  const uint64_t pixel_count = uint64_t{h.width} * h.height;
  const uint64_t out_bytes = pixel_count * out_channels;

  // Skip the image ID, then read the colour map (present, and skipped, even for types 2/3).
  size_t pos = kHeaderBytes + h.id_length;
  if (pos > size) throw InputError(name, 0, "truncated TGA: image ID field runs past the end");
  const int map_entry_bytes = (h.map_entry_bits + 7) / 8;
  const uint8_t* map = nullptr;
  if (h.colour_map_type == 1) {
    const size_t map_bytes = size_t{h.map_length} * map_entry_bytes;
    if (map_bytes > size - pos) {
      throw InputError(name, 0, "truncated TGA: colour map runs past the end");
    }
    map = data + pos;
    pos += map_bytes;
  }

  const int pixel_bytes = (h.pixel_bits + 7) / 8;
  const size_t remaining = size - pos;
  // Refuse, before allocating, a pixel count the remaining bytes cannot encode: raw data needs
  // pixel_bytes per pixel, RLE at least 1 + pixel_bytes per 128 pixels.
  const uint64_t max_pixels =
      rle ? uint64_t{remaining} / (1 + pixel_bytes) * 128 : uint64_t{remaining} / pixel_bytes;
  if (pixel_count > max_pixels) {
    throw InputError(name, 0,
                     "truncated TGA: pixel data for " + std::to_string(h.width) + "x" +
                         std::to_string(h.height) + " runs past the end");
  }

  // Decode the stored pixel stream (file order) straight into output colours.
  Image8 image;
  image.width = h.width;
  image.height = h.height;
  image.channels = out_channels;
  std::vector<uint8_t> stream(static_cast<size_t>(out_bytes));
  const uint8_t* src = data + pos;
  const uint8_t* const end = data + size;

  auto convert_pixel = [&](const uint8_t* stored, uint8_t* dst) {
    if (!mapped) {
      convert_colour(stored, h.pixel_bits, out_channels, dst);
      return;
    }
    const unsigned index = h.pixel_bits == 8 ? stored[0] : read_u16(stored);
    // The map's first entry index offsets every stored index (TGA 2.0, field 4.1).
    if (index < h.map_first_entry || index - h.map_first_entry >= h.map_length) {
      throw InputError(name, 0,
                       "TGA colour-map index " + std::to_string(index) +
                           " is outside the map (entries " + std::to_string(h.map_first_entry) +
                           ".." + std::to_string(h.map_first_entry + h.map_length - 1) + ")");
    }
    convert_colour(map + size_t{index - h.map_first_entry} * map_entry_bytes, h.map_entry_bits,
                   out_channels, dst);
  };

  uint8_t* out = stream.data();
  if (!rle) {
    for (uint64_t i = 0; i < pixel_count; ++i, src += pixel_bytes, out += out_channels) {
      convert_pixel(src, out);
    }
  } else {
    // Packets run over the whole pixel stream: TGA 2.0 forbids crossing scanlines, but real
    // writers do it (see assets/tga_orientation_rle), and the stream stays well defined.
    uint64_t done = 0;
    while (done < pixel_count) {
      if (src >= end) throw InputError(name, 0, "truncated TGA: RLE data runs past the end");
      const uint8_t packet = *src++;
      const uint64_t count = (packet & 0x7F) + 1u;
      if (count > pixel_count - done) {
        throw InputError(name, 0, "corrupt TGA: RLE packet runs past the last pixel");
      }
      if (packet & 0x80) {
        if (static_cast<size_t>(end - src) < static_cast<size_t>(pixel_bytes)) {
          throw InputError(name, 0, "truncated TGA: RLE data runs past the end");
        }
        convert_pixel(src, out);
        src += pixel_bytes;
        for (uint64_t k = 1; k < count; ++k) {
          std::memcpy(out + k * out_channels, out, out_channels);
        }
      } else {
        if (static_cast<uint64_t>(end - src) < count * pixel_bytes) {
          throw InputError(name, 0, "truncated TGA: RLE data runs past the end");
        }
        for (uint64_t k = 0; k < count; ++k, src += pixel_bytes) {
          convert_pixel(src, out + k * out_channels);
        }
      }
      out += count * out_channels;
      done += count;
    }
  }

  // Reorder into rows top first, left to right. Without the top-to-bottom bit the file's first
  // row is the bottom one; with the right-to-left bit its first pixel is the right-most.
  const bool top_first = h.descriptor & kTopToBottom;
  const bool right_first = h.descriptor & kRightToLeft;
  const size_t row_bytes = size_t{h.width} * out_channels;
  if (top_first && !right_first) {
    image.pixels = std::move(stream);
    return image;
  }
  image.pixels.resize(stream.size());
  for (int row = 0; row < h.height; ++row) {
    const uint8_t* src_row = stream.data() + size_t(row) * row_bytes;
    const int out_row = top_first ? row : h.height - 1 - row;
    uint8_t* dst_row = image.pixels.data() + size_t(out_row) * row_bytes;
    if (!right_first) {
      std::memcpy(dst_row, src_row, row_bytes);
      continue;
    }
    for (int x = 0; x < h.width; ++x) {
      std::memcpy(dst_row + size_t(h.width - 1 - x) * out_channels,
                  src_row + size_t(x) * out_channels, out_channels);
    }
  }
  return image;
}

}  // namespace facet
