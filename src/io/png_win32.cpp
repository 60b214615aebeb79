// PNG in and out in the Windows build, which has no libspng (Debian packages no zlib for
// MinGW-w64); CMake compiles this file there in place of png.cpp. Decoding goes through
// stb_image's PNG path in stb_image.cpp, under the same limits as JPEG and BMP (dimensions,
// decoded size, a per-decode allocation budget), but without png.cpp's extra checks: stb does
// not verify chunk CRCs and accepts a file cut after its image data. Encoding uses
// stb_image_write into memory (encode_png).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "io/image_io.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC  // internal linkage, like stb_image.cpp
#define STBI_WRITE_NO_STDIO     // the bytes go to a temporary file and a rename
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace facet {
namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  const auto* bytes = static_cast<const uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

Image8 decode_png(const uint8_t* data, size_t size, const std::string& name, const Limits& limits,
                  uint64_t max_texels) {
  return decode_stb(data, size, name, limits, max_texels);
}

std::vector<uint8_t> encode_png16(const std::string& path, int, int, const uint16_t*, int) {
  throw std::runtime_error(path +
                           ": this build writes no 16-bit PNG (stb's writer has none): use .npy");
}

std::vector<uint8_t> encode_png(const std::string& path, const Image8& image, int level) {
  if (image.channels < 1 || image.channels > 4 || image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels) {
    throw std::invalid_argument("encode_png: malformed image for " + path);
  }
  // stb's own deflate compresses at its quality 5 at the least; the filter rule is libspng's
  // (facet/image_file.h). Both are stb globals: the CLI encodes on one thread.
  stbi_write_png_compression_level = level;
  stbi_write_force_png_filter = level < 6 ? 1 : -1;  // 1: SUB
  std::vector<uint8_t> png;
  if (!stbi_write_png_to_func(&append_bytes, &png, image.width, image.height, image.channels,
                              image.pixels.data(), image.width * image.channels)) {
    throw std::runtime_error(path + ": cannot encode PNG");
  }
  return png;
}

}  // namespace facet
