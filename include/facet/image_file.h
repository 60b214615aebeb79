// Writing what facet renders: 8-bit PNG and float32 .npy/.pfm, always through a temporary file
// in the target folder and a rename, so a reader never sees a half-written file (SPEC §2).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "facet/facet.h"

namespace facet {

// Throws InputError unless `path` ends in one of `extensions` (lower case, with the dot).
FACET_API void check_output_path(const std::string& path,
                                 std::initializer_list<const char*> extensions);
// The same for the file types of output `aov` (SPEC §10): color .png; linear, depth,
// window_depth and normal .npy or .pfm; uv .npy; the ids .npy (int32) or .png (16-bit grey
// holding id + 1, so 0 is "none").
FACET_API void check_output_path(const std::string& path, Aov aov);

// PNG compression: zlib's level, 0 (stored) to 9 (smallest). Below 6 every row is SUB-filtered;
// from 6 up the encoder tries each filter per row and keeps the smallest, as most PNG writers
// do by default. Level 1 is the default: on a 1920×1080 render it encodes in about a fifth of
// the time of level 6 for a file 17% larger (README, section Performance).
inline constexpr int kDefaultPngLevel = 1;

// rgba: width*height*4 bytes, rows top first. Throws std::runtime_error on I/O failure.
FACET_API void write_png_rgba(const std::string& path, int width, int height, const uint8_t* rgba,
                              int level = kDefaultPngLevel);

// ids: width*height int32 (-1 for none), rows top first, as a 16-bit grey PNG holding id + 1, so
// that 0 is "none" (SPEC §10); InputError for an id over 65534, which does not fit.
FACET_API void write_id_png(const std::string& path, int width, int height, const int32_t* ids,
                            int level = kDefaultPngLevel);

// pixels: width*height*channels floats (channels 1 or 3), rows top first. `.npy` keeps that
// order; `.pfm` stores rows bottom first, as the format defines.
FACET_API void write_float_file(const std::string& path, int width, int height, int channels,
                                const float* pixels);

// A command's outputs, all or nothing: each add_* writes its file's complete new content to a
// temporary beside it; commit() then renames them all into place. Until commit() every target
// is as it was, and a failure on the way (a folder that does not exist, a full disk) or the
// destruction of an uncommitted set removes the temporaries. A process killed between two of
// commit()'s renames can leave some targets new and some old, each one complete.
class FACET_API OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  void add_png_rgba(const std::string& path, int width, int height, const uint8_t* rgba,
                    int level = kDefaultPngLevel);
  void add_float_file(const std::string& path, int width, int height, int channels,
                      const float* pixels);
  // Output `aov` of `frame` (which must hold it), as its extension says (check_output_path).
  void add_output(const std::string& path, const Framebuffer& frame, Aov aov,
                  int png_level = kDefaultPngLevel);
  // Throws std::runtime_error naming the target whose rename failed (those before it are in
  // place, those after it left as they were).
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> pending_;  // (temporary, target)
};

}  // namespace facet
