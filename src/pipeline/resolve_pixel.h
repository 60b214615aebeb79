// The resolve of one output pixel (SPEC §4), shared by the CPU resolve stage (resolve.cpp) and
// the CUDA backend (core/hd.h): averages the pixel's ssaa×ssaa block of shaded colours in linear
// space, applies exposure, clamps to [0,1] and encodes with the exact sRGB transfer function,
// rounded to 8 bits; its depth is the nearest covered sample of the block, 1 where none is.
// Over a transparent background (SPEC §3) its alpha is the share of covered samples, and its
// colour theirs alone: the block's average, whose background samples are black, divided by
// that share.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "core/hd.h"

namespace facet {

// The 8-bit sRGB encoding of clamp(L, 0, 1), rounded to nearest: code k is output exactly when
// L lies in [t(k-1), t(k)), where t(k) is the linear value whose exact encoding is (k+0.5)/255.
// Comparing with these 255 thresholds gives the correctly rounded code of the exact
// IEC 61966-2-1 curve with no pow() per pixel. A 4096-bucket table gives the code at the start
// of L's bucket; the curve's slope never exceeds 12.92, i.e. 12.92·255 < 4096 codes per unit,
// so at most one threshold falls inside a bucket and one comparison finishes the job.
struct SrgbTables {
  static constexpr int kBuckets = 4096;
  float threshold[256];
  uint8_t bucket_code[kBuckets + 1];  // bucket kBuckets holds L = 1 exactly: code 255
};
const SrgbTables& srgb_tables();  // built once, on first use

// Branch-free: a resolve sees light and dark, in and out of [0, 1], in no order a predictor
// could learn. The clamp is written so that NaN takes 0, and threshold[255] = ∞ keeps 255.
FACET_HD inline uint8_t srgb_encode(const SrgbTables& tables, float linear) {
  float clamped = linear > 0.0f ? linear : 0.0f;
  clamped = clamped < 1.0f ? clamped : 1.0f;
  const int code = tables.bucket_code[int(clamped * SrgbTables::kBuckets)];
  return uint8_t(code + (clamped >= tables.threshold[code] ? 1 : 0));
}

// Where resolve_pixel reads and writes: the sample grid (grid_width pixels a row, `samples`
// depths per pixel, its first pixel at grid position (grid_x0, grid_y0): the whole grid, or one
// tile of it) and the output rows of `width` pixels.
struct ResolveTarget {
  const glm::vec3* linear_in;  // per sample-grid pixel
  const float* depth_in;       // per sample
  int grid_width, samples, ssaa, width;
  float exposure;
  const SrgbTables* srgb;
  uint8_t* rgba8;     // 4 per output pixel
  float* depth;       // 1 per output pixel
  float* linear_out;  // 3 per output pixel, or null
  int grid_x0 = 0, grid_y0 = 0;
  bool transparent = false;
};

FACET_HD inline void resolve_pixel(const ResolveTarget& r, int x, int y) {
  const int samples = r.samples, ssaa = r.ssaa;
  glm::vec3 sum(0.0f);
  float nearest = 1.0f;
  int covered = 0;  // samples with depth < 1: depth is cleared to 1 and tested LESS
  for (int sy = 0; sy < ssaa; ++sy) {
    for (int sx = 0; sx < ssaa; ++sx) {
      const size_t p =
          size_t(y * ssaa + sy - r.grid_y0) * r.grid_width + size_t(x * ssaa + sx - r.grid_x0);
      sum += r.linear_in[p];
      for (int s = 0; s < samples; ++s) {
        const float d = r.depth_in[p * samples + s];
        nearest = d < nearest ? d : nearest;
        covered += d < 1.0f ? 1 : 0;
      }
    }
  }
  // ssaa = 1 divides by 1: the colour passes unchanged.
  glm::vec3 colour = ssaa == 1 ? sum : sum * (1.0f / float(ssaa * ssaa));
  uint8_t alpha = 255;
  if (r.transparent) {
    const int all = ssaa * ssaa * samples;
    // A fully covered pixel divides by exactly 1: its colour is the opaque picture's.
    colour = covered == 0 ? glm::vec3(0.0f) : colour / (float(covered) / float(all));
    alpha = uint8_t((covered * 510 + all) / (2 * all));  // covered/all · 255, rounded
  }
  const size_t o = size_t(y) * r.width + x;
  if (r.linear_out) {
    r.linear_out[o * 3 + 0] = colour.r;
    r.linear_out[o * 3 + 1] = colour.g;
    r.linear_out[o * 3 + 2] = colour.b;
  }
  r.rgba8[o * 4 + 0] = srgb_encode(*r.srgb, colour.r * r.exposure);
  r.rgba8[o * 4 + 1] = srgb_encode(*r.srgb, colour.g * r.exposure);
  r.rgba8[o * 4 + 2] = srgb_encode(*r.srgb, colour.b * r.exposure);
  r.rgba8[o * 4 + 3] = alpha;
  r.depth[o] = nearest;
}

}  // namespace facet
