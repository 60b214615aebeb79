// Writing what facet renders: 8-bit PNG and float32 .npy/.pfm, always through a temporary file
// in the target folder and a rename, so a reader never sees a half-written file (SPEC §2).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>

namespace facet {

// Throws InputError unless `path` ends in one of `extensions` (lower case, with the dot).
void check_output_path(const std::string& path, std::initializer_list<const char*> extensions);

// rgba: width*height*4 bytes, rows top first. Throws std::runtime_error on I/O failure.
void write_png_rgba(const std::string& path, int width, int height, const uint8_t* rgba);

// pixels: width*height*channels floats (channels 1 or 3), rows top first. `.npy` keeps that
// order; `.pfm` stores rows bottom first, as the format defines.
void write_float_file(const std::string& path, int width, int height, int channels,
                      const float* pixels);

}  // namespace facet
