// Resolve stage: linear colour per sample-grid pixel → the output Framebuffer. Averages each
// ssaa×ssaa block in linear space, then applies exposure, clamps to [0,1] and encodes with the
// exact sRGB transfer function, rounded to 8 bits (SPEC §4). Depth: the nearest covered sample
// of the block, 1 where none is.
#include <algorithm>
#include <cmath>

#include "pipeline/stages.h"

namespace facet {
namespace {

uint8_t encode_srgb(float linear) {
  float c = std::clamp(linear, 0.0f, 1.0f);
  float encoded = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return uint8_t(std::floor(encoded * 255.0f + 0.5f));
}

}  // namespace

void run_resolve(const std::vector<glm::vec3>& linear, const VisibilityBuffer& visibility,
                 int ssaa, float exposure, Framebuffer& out) {
  const int width = visibility.width / ssaa, height = visibility.height / ssaa;
  out.width = width;
  out.height = height;
  out.rgba8.resize(size_t(width) * height * 4);
  out.depth.resize(size_t(width) * height);
  out.linear.resize(size_t(width) * height * 3);
  const int samples = visibility.samples;
  const float weight = 1.0f / float(ssaa * ssaa);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      glm::vec3 sum(0.0f);
      float nearest = 1.0f;
      for (int sy = 0; sy < ssaa; ++sy) {
        for (int sx = 0; sx < ssaa; ++sx) {
          size_t p = size_t(y * ssaa + sy) * visibility.width + size_t(x * ssaa + sx);
          sum += linear[p];
          for (int s = 0; s < samples; ++s)
            nearest = std::min(nearest, visibility.depth[p * samples + s]);
        }
      }
      glm::vec3 colour = sum * weight;
      size_t o = size_t(y) * width + x;
      out.linear[o * 3 + 0] = colour.r;
      out.linear[o * 3 + 1] = colour.g;
      out.linear[o * 3 + 2] = colour.b;
      out.rgba8[o * 4 + 0] = encode_srgb(colour.r * exposure);
      out.rgba8[o * 4 + 1] = encode_srgb(colour.g * exposure);
      out.rgba8[o * 4 + 2] = encode_srgb(colour.b * exposure);
      out.rgba8[o * 4 + 3] = 255;
      out.depth[o] = nearest;
    }
  }
}

}  // namespace facet
