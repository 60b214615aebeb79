// PNG in and out through libspng (the only file that includes <spng.h>). Decoding checks every
// chunk CRC, caps dimensions, chunk memory and decoded size before anything large is allocated;
// encoding builds the file in memory (encode_png), for write_png or a set of outputs to commit.
#include <spng.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "io/image_io.h"

namespace facet {
namespace {

// Ancillary chunks (text, ICC profiles, ...) are cached by spng; textures need none of them,
// so a few MiB is generous, and a hostile file cannot make spng hold more.
constexpr size_t kChunkCacheBytes = 16u << 20;

// DEFLATE cannot expand data by more than 1032:1 (a 258-byte match per 2 bits), so a PNG
// whose filtered scanlines would need more than this many bytes per compressed byte is
// truncated or lying about its size; refusing it early stops small decompression bombs from
// allocating their claimed size.
constexpr uint64_t kMaxDeflateRatio = 1032;

struct SpngDeleter {
  void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};
using SpngContext = std::unique_ptr<spng_ctx, SpngDeleter>;

int png_samples(uint8_t colour_type) {
  switch (colour_type) {
    case SPNG_COLOR_TYPE_GRAYSCALE:
      return 1;
    case SPNG_COLOR_TYPE_TRUECOLOR:
      return 3;
    case SPNG_COLOR_TYPE_INDEXED:
      return 1;
    case SPNG_COLOR_TYPE_GRAYSCALE_ALPHA:
      return 2;
    case SPNG_COLOR_TYPE_TRUECOLOR_ALPHA:
      return 4;
  }
  return 4;
}

// Walks the chunk lengths (spng has already checked every CRC on the way) to see that the file
// holds a whole IEND chunk.
bool has_complete_iend(const uint8_t* data, size_t size) {
  size_t pos = 8;  // after the signature
  while (size - pos >= 12) {
    const uint64_t length = (uint64_t{data[pos]} << 24) | (uint64_t{data[pos + 1]} << 16) |
                            (uint64_t{data[pos + 2]} << 8) | data[pos + 3];
    if (length > size - pos - 12) return false;
    if (std::memcmp(data + pos + 4, "IEND", 4) == 0) return true;
    pos += 12 + length;
  }
  return false;
}

// A palette PNG whose pixels name entries its PLTE does not have: spng fills them in silently
// (with black), so a broken file would pass for a good one. The indices are decoded once more,
// as they are stored (SPNG_FMT_PNG: packed at the file's bit depth), and each checked. Only
// where the palette is shorter than the bit depth can address.
void check_palette_indices(const uint8_t* data, size_t size, const std::string& name,
                           const spng_ihdr& ihdr, uint32_t entries) {
  if (entries >= (1u << ihdr.bit_depth)) return;
  SpngContext ctx(spng_ctx_new(0));
  if (!ctx) throw std::runtime_error("libspng: cannot create a decoder context");
  size_t raw_len = 0;
  int err = spng_set_png_buffer(ctx.get(), data, size);
  if (!err) err = spng_decoded_image_size(ctx.get(), SPNG_FMT_PNG, &raw_len);
  std::vector<uint8_t> raw(raw_len);
  if (!err) err = spng_decode_image(ctx.get(), raw.data(), raw_len, SPNG_FMT_PNG, 0);
  if (err) throw InputError(name, 0, std::string("bad PNG: ") + spng_strerror(err));
  const size_t row_bytes = (size_t(ihdr.width) * ihdr.bit_depth + 7) / 8;
  const int depth = ihdr.bit_depth, mask = (1 << depth) - 1;
  for (uint32_t y = 0; y < ihdr.height; ++y) {
    const uint8_t* row = raw.data() + size_t(y) * row_bytes;
    for (uint32_t x = 0; x < ihdr.width; ++x) {
      const size_t bit = size_t(x) * depth;
      const uint32_t index = (row[bit / 8] >> (8 - depth - int(bit % 8))) & mask;
      if (index >= entries)
        throw InputError(name, 0,
                         "bad PNG: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                             ") is palette entry " + std::to_string(index) + ", but its PLTE has " +
                             std::to_string(entries));
    }
  }
}

}  // namespace

Image8 decode_png(const uint8_t* data, size_t size, const std::string& name, const Limits& limits,
                  uint64_t max_texels) {
  SpngContext ctx(spng_ctx_new(0));
  if (!ctx) throw std::runtime_error("libspng: cannot create a decoder context");
  auto fail = [&](const std::string& what, int err) {
    throw InputError(name, 0, "bad PNG: " + what + " (" + spng_strerror(err) + ")");
  };

  // A wrong CRC is an error for ancillary chunks too (spng's default silently drops them), so
  // a corrupt file is never half-trusted.
  int err = spng_set_crc_action(ctx.get(), SPNG_CRC_ERROR, SPNG_CRC_ERROR);
  if (!err) {
    const auto dim = static_cast<uint32_t>(limits.max_texture_dimension);
    err = spng_set_image_limits(ctx.get(), dim, dim);
  }
  // No chunk can be longer than the file itself, nor than the cache that caps what spng keeps
  // in memory (spng refuses a chunk limit over the cache's, which refused every PNG file over
  // 16 MB; image data is streamed, not cached).
  if (!err)
    err = spng_set_chunk_limits(ctx.get(), std::min(size, kChunkCacheBytes), kChunkCacheBytes);
  if (!err) err = spng_set_png_buffer(ctx.get(), data, size);
  if (err) fail("cannot set up the decoder", err);

  spng_ihdr ihdr{};
  err = spng_get_ihdr(ctx.get(), &ihdr);
  if (err == SPNG_EUSER_WIDTH || err == SPNG_EUSER_HEIGHT) {
    // spng fills in no header when it refuses one: the size is read from IHDR itself, which
    // spng has found where PNG puts it (bytes 16..23). It is over the size limit, so this throws.
    auto be32 = [&](size_t at) {
      return (uint32_t{data[at]} << 24) | (uint32_t{data[at + 1]} << 16) |
             (uint32_t{data[at + 2]} << 8) | data[at + 3];
    };
    check_image_size(name, be32(16), be32(20), 1, limits, max_texels);
  }
  if (err) fail("cannot read the header", err);

  // Keep grey, grey+alpha, RGB and RGBA as they are where the file is 8-bit (SPNG_FMT_PNG is then
  // exactly that layout); low-bit grey is widened with G8; anything else (palette, tRNS, 16-bit)
  // becomes RGB8 or RGBA8, spng scaling 16-bit samples to 8 bits.
  spng_trns trns{};
  err = spng_get_trns(ctx.get(), &trns);
  if (err && err != SPNG_ECHUNKAVAIL) fail("cannot read the chunks before the image data", err);
  const bool has_trns = err == 0;
  int fmt = SPNG_FMT_RGBA8;
  int channels = 4;
  int flags = SPNG_DECODE_TRNS;
  const bool grey = ihdr.color_type == SPNG_COLOR_TYPE_GRAYSCALE;
  if (ihdr.bit_depth == 8 && !has_trns && ihdr.color_type != SPNG_COLOR_TYPE_INDEXED) {
    fmt = SPNG_FMT_PNG;
    channels = png_samples(ihdr.color_type);
    flags = 0;  // SPNG_FMT_PNG takes no decode flags
  } else if (grey && ihdr.bit_depth < 8 && !has_trns) {
    fmt = SPNG_FMT_G8;
    channels = 1;
    flags = 0;  // nor does G8
  } else if (!has_trns && (grey || ihdr.color_type == SPNG_COLOR_TYPE_TRUECOLOR)) {
    fmt = SPNG_FMT_RGB8;
    channels = 3;
  }

  // Every format above is 8 bits a channel, so this is the size spng gives below.
  check_image_size(name, ihdr.width, ihdr.height, channels, limits, max_texels);

  size_t out_len = 0;
  err = spng_decoded_image_size(ctx.get(), fmt, &out_len);
  if (err) fail("cannot size the image", err);
  const uint64_t row_bits = uint64_t{ihdr.width} * png_samples(ihdr.color_type) * ihdr.bit_depth;
  const uint64_t filtered_bytes = uint64_t{ihdr.height} * (1 + (row_bits + 7) / 8);
  if (filtered_bytes > kMaxDeflateRatio * size + 1024) {
    throw InputError(name, 0,
                     "truncated PNG: " + std::to_string(size) + " bytes cannot hold a " +
                         std::to_string(ihdr.width) + "x" + std::to_string(ihdr.height) + " image");
  }

  Image8 image;
  image.width = static_cast<int>(ihdr.width);
  image.height = static_cast<int>(ihdr.height);
  image.channels = channels;
  image.pixels.resize(out_len);
  err = spng_decode_image(ctx.get(), image.pixels.data(), out_len, fmt, flags);
  if (err) fail("cannot decode the image", err);
  if (ihdr.color_type == SPNG_COLOR_TYPE_INDEXED) {
    spng_plte plte{};
    err = spng_get_plte(ctx.get(), &plte);
    if (err) fail("cannot read the palette", err);
    check_palette_indices(data, size, name, ihdr, plte.n_entries);
  }
  // Read on to IEND so CRC errors in chunks after the image data are caught as well.
  err = spng_decode_chunks(ctx.get());
  if (err) fail("corrupt chunk after the image data", err);
  // spng accepts a file that ends inside or before IEND; a cut file is still a cut file.
  if (!has_complete_iend(data, size)) {
    throw InputError(name, 0, "truncated PNG: it ends before its IEND chunk");
  }
  return image;
}

namespace {

// libspng's encoder for `ihdr` over the rows `pixels` (16-bit samples in host order).
std::vector<uint8_t> encode_with_spng(const std::string& path, const spng_ihdr& ihdr,
                                      const void* pixels, size_t size, int level) {
  SpngContext ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) throw std::runtime_error("libspng: cannot create an encoder context");
  int err = spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
  if (!err) err = spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, level);
  // libspng's adaptive choice filters every row five ways; at the fast levels that costs more
  // than the compression itself (a 1920×1080 render: 152 ms against 56 ms with SUB alone).
  if (!err && level < 6)
    err = spng_set_option(ctx.get(), SPNG_FILTER_CHOICE, SPNG_FILTER_CHOICE_SUB);
  spng_ihdr header = ihdr;
  if (!err) err = spng_set_ihdr(ctx.get(), &header);
  if (!err) err = spng_encode_image(ctx.get(), pixels, size, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
  size_t png_size = 0;
  void* png = nullptr;
  if (!err) png = spng_get_png_buffer(ctx.get(), &png_size, &err);
  if (err || !png) {
    std::free(png);
    throw std::runtime_error(path + ": cannot encode PNG (" + spng_strerror(err) + ")");
  }
  // spng hands over a malloc'ed buffer that the caller frees.
  std::unique_ptr<void, decltype(&std::free)> owned(png, &std::free);
  const auto* bytes = static_cast<const uint8_t*>(png);
  return std::vector<uint8_t>(bytes, bytes + png_size);
}

}  // namespace

std::vector<uint8_t> encode_png16(const std::string& path, int width, int height,
                                  const uint16_t* values, int level) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("encode_png16: empty image " + path);
  spng_ihdr ihdr{};
  ihdr.width = static_cast<uint32_t>(width);
  ihdr.height = static_cast<uint32_t>(height);
  ihdr.bit_depth = 16;
  ihdr.color_type = SPNG_COLOR_TYPE_GRAYSCALE;
  // SPNG_FMT_PNG takes 16-bit samples in host order and writes them big-endian, as PNG says.
  return encode_with_spng(path, ihdr, values, size_t(width) * height * 2, level);
}

std::vector<uint8_t> encode_png(const std::string& path, const Image8& image, int level) {
  if (image.channels < 1 || image.channels > 4 || image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels) {
    throw std::invalid_argument("encode_png: malformed image for " + path);
  }
  static constexpr uint8_t kColourTypes[] = {
      SPNG_COLOR_TYPE_GRAYSCALE, SPNG_COLOR_TYPE_GRAYSCALE_ALPHA, SPNG_COLOR_TYPE_TRUECOLOR,
      SPNG_COLOR_TYPE_TRUECOLOR_ALPHA};
  spng_ihdr ihdr{};
  ihdr.width = static_cast<uint32_t>(image.width);
  ihdr.height = static_cast<uint32_t>(image.height);
  ihdr.bit_depth = 8;
  ihdr.color_type = kColourTypes[image.channels - 1];
  return encode_with_spng(path, ihdr, image.pixels.data(), image.pixels.size(), level);
}

}  // namespace facet
