// Resolve stage: linear colour per sample-grid pixel → the output Framebuffer. Averages each
// ssaa×ssaa block in linear space, then applies exposure, clamps to [0,1] and encodes with the
// exact sRGB transfer function, rounded to 8 bits (SPEC §4). Depth: the nearest covered sample
// of the block, 1 where none is.
#include <algorithm>
#include <cmath>

#include "pipeline/stages.h"

namespace facet {
namespace {

// The 8-bit sRGB encoding of clamp(L, 0, 1), rounded to nearest: code k is output exactly when
// L lies in [t(k-1), t(k)), where t(k) is the linear value whose exact encoding is (k+0.5)/255.
// Comparing with these 255 thresholds gives the correctly rounded code of the exact
// IEC 61966-2-1 curve with no pow() per pixel. A 4096-bucket table gives the code at the start
// of L's bucket; the curve's slope never exceeds 12.92, i.e. 12.92·255 < 4096 codes per unit,
// so at most one threshold falls inside a bucket and one comparison finishes the job.
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (int k = 0; k < 255; ++k) {
      double e = (k + 0.5) / 255.0;
      threshold_[k] = float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    }
    threshold_[255] = INFINITY;
    for (int b = 0; b < kBuckets; ++b) {
      float start = float(b) / kBuckets;
      int code = 0;
      while (code < 255 && threshold_[code] <= start) ++code;
      bucket_code_[b] = uint8_t(code);
    }
  }
  uint8_t encode(float linear) const {
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    int code = bucket_code_[int(linear * kBuckets)];
    return uint8_t(code + (linear >= threshold_[code] ? 1 : 0));
  }

 private:
  static constexpr int kBuckets = 4096;
  float threshold_[256];
  uint8_t bucket_code_[kBuckets];
};

}  // namespace

void prepare_framebuffer(int width, int height, bool keep_linear, Framebuffer& out) {
  out.width = width;
  out.height = height;
  out.rgba8.resize(size_t(width) * height * 4);
  out.depth.resize(size_t(width) * height);
  out.linear.resize(keep_linear ? size_t(width) * height * 3 : 0);
}

void run_resolve(const std::vector<glm::vec3>& linear, const VisibilityBuffer& visibility, int ssaa,
                 float exposure, int row_begin, int row_end, Framebuffer& out) {
  const int width = out.width;
  const int samples = visibility.samples;
  const float weight = 1.0f / float(ssaa * ssaa);
  static const SrgbEncoder srgb;
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < width; ++x) {
      glm::vec3 colour;
      float nearest = 1.0f;
      if (ssaa == 1) {  // the common case, without the block loops
        const size_t p = size_t(y) * visibility.width + size_t(x);
        colour = linear[p];
        const float* depth = &visibility.depth[p * samples];
        for (int s = 0; s < samples; ++s) nearest = std::min(nearest, depth[s]);
      } else {
        glm::vec3 sum(0.0f);
        for (int sy = 0; sy < ssaa; ++sy) {
          for (int sx = 0; sx < ssaa; ++sx) {
            size_t p = size_t(y * ssaa + sy) * visibility.width + size_t(x * ssaa + sx);
            sum += linear[p];
            for (int s = 0; s < samples; ++s)
              nearest = std::min(nearest, visibility.depth[p * samples + s]);
          }
        }
        colour = sum * weight;
      }
      size_t o = size_t(y) * width + x;
      if (!out.linear.empty()) {
        out.linear[o * 3 + 0] = colour.r;
        out.linear[o * 3 + 1] = colour.g;
        out.linear[o * 3 + 2] = colour.b;
      }
      out.rgba8[o * 4 + 0] = srgb.encode(colour.r * exposure);
      out.rgba8[o * 4 + 1] = srgb.encode(colour.g * exposure);
      out.rgba8[o * 4 + 2] = srgb.encode(colour.b * exposure);
      out.rgba8[o * 4 + 3] = 255;
      out.depth[o] = nearest;
    }
  }
}

}  // namespace facet
