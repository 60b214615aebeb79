// Image files in and out. Decoders: facet's own TGA (tga.cpp), libspng for PNG (png.cpp),
// stb_image compiled inside facet with facet's limits for JPEG/BMP (stb_image.cpp). Writers
// go through write_file_atomically, so no output is ever left half-written.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/limits.h"
#include "facet/image_file.h"

namespace facet {

// 8-bit image, rows top first (row 0 is the top of the picture as displayed), channels
// interleaved. channels is 1 (grey), 2 (grey+alpha), 3 (RGB) or 4 (RGBA).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<uint8_t> pixels;  // width * height * channels
};

// Decodes a TGA/PNG/JPEG/BMP file, picking the decoder by magic bytes (TGA, which has none,
// by extension). Throws InputError naming the file for a missing, truncated or corrupt (PNG
// CRC) image, LimitError for an over-limit one (either side > limits.max_texture_dimension,
// more decoded bytes than limits.max_texture_bytes_total, or more than `max_texels` pixels —
// what a caller that keeps more per pixel than the 8-bit image passes to stay in its budget).
// Every limit is checked from the header, before the image is allocated.
Image8 load_image(const std::string& path, const Limits& limits, uint64_t max_texels = UINT64_MAX);

// The decoders, on an image already in memory. `name` is used in error messages.
Image8 decode_tga(const uint8_t* data, size_t size, const std::string& name, const Limits& limits,
                  uint64_t max_texels = UINT64_MAX);
Image8 decode_png(const uint8_t* data, size_t size, const std::string& name, const Limits& limits,
                  uint64_t max_texels = UINT64_MAX);
Image8 decode_stb(const uint8_t* data, size_t size, const std::string& name, const Limits& limits,
                  uint64_t max_texels = UINT64_MAX);

// The decoders' one check of an image's size, from its header, with one message for each
// failure: InputError for a side of 0; LimitError for a side over limits.max_texture_dimension,
// more than limits.max_texture_bytes_total bytes decoded (`channels` per pixel), or more than
// `max_texels` pixels.
void check_image_size(const std::string& name, uint64_t width, uint64_t height, int channels,
                      const Limits& limits, uint64_t max_texels);

// An 8-bit PNG (1..4 channels) encoded in memory (libspng; stb in the Windows build) at `level`
// (facet/image_file.h); `path` names it in messages. Throws std::runtime_error when it cannot
// be encoded.
std::vector<uint8_t> encode_png(const std::string& path, const Image8& image,
                                int level = kDefaultPngLevel);
// encode_png through a temporary file and rename (write_file_atomically).
void write_png(const std::string& path, const Image8& image);

// A 16-bit grey PNG of width*height values, rows top first. Throws std::runtime_error when it
// cannot be encoded (the Windows build, whose stb writer has no 16-bit form, always).
std::vector<uint8_t> encode_png16(const std::string& path, int width, int height,
                                  const uint16_t* values, int level = kDefaultPngLevel);

// A float32 image (rows top first in `pixels`, channels 1 to 3) as .npy (rows top first, shape
// (H,W) or (H,W,C), little-endian '<f4') or .pfm (1 or 3 channels, rows bottom first, as PFM
// defines, negative scale = little-endian), chosen by the extension of `path`. Throws
// InputError for another.
std::vector<uint8_t> encode_float_image(const std::string& path, int width, int height,
                                        int channels, const float* pixels);
// Per-pixel ids (int32, -1 for none; rows top first) as .npy ('<i4', shape (H,W)) or as a 16-bit
// grey PNG holding id + 1, so that 0 is "none" (SPEC §10); an id over 65534 does not fit the PNG
// and is an InputError, as is another extension.
std::vector<uint8_t> encode_id_image(const std::string& path, int width, int height,
                                     const int32_t* ids, int png_level = kDefaultPngLevel);
// encode_float_image through a temporary file and rename (write_file_atomically).
void write_float_image(const std::string& path, int width, int height, int channels,
                       const float* pixels);

// Reads a whole regular file (a folder, device, FIFO or socket is refused before it is read, so
// /dev/zero or a pipe cannot hang or exhaust memory), refusing one over max_bytes (LimitError).
// Throws InputError("FILE: cannot open ...").
std::vector<uint8_t> read_file(const std::string& path, uint64_t max_bytes);
// The same under `limits`: max_file_bytes, and the sandbox checked first.
std::vector<uint8_t> read_file(const std::string& path, const Limits& limits);
std::string read_text_file(const std::string& path, const Limits& limits);

// A path that a file (a scene, an OBJ, an MTL) names relative to its own folder, as the file
// wrote it: "a/../b" is not folded to "b", which through a link to a folder "a" is elsewhere.
std::string path_beside(const std::string& folder, const std::string& name);

// Throws LimitError naming `path` unless limits.sandbox is empty or `path` resolves (absolute,
// symlinks and ".." followed as far as the path exists) to the sandbox folder or below it.
void check_sandbox(const std::string& path, const Limits& limits);

// Writes bytes to a new temporary file beside `path` (the same folder, so the rename that
// commits it is atomic), flushed to disk, and returns its name. Throws std::runtime_error
// naming `path` (the temporary removed) when it cannot.
std::string write_temporary(const std::string& path, const std::vector<uint8_t>& bytes);
// Renames `temporary` onto `path` and flushes the folder; on failure removes the temporary and
// throws std::runtime_error naming `path`.
void commit_temporary(const std::string& temporary, const std::string& path);
// Both: `path` is always either its old self or the complete new file.
void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace facet
