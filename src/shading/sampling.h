// Texture sampling as SPEC §4 defines it (the GL rules): repeat wrap, texel centres at
// ((i+0.5)/W, (j+0.5)/H), nearest and bilinear per level, trilinear = GL_LINEAR_MIPMAP_LINEAR
// with λ = log2 ρ, and the probe scheme of EXT_texture_filter_anisotropic.
// Shared with the CUDA backend (core/hd.h): the samplers read a TextureView, plain pointers to
// the mip levels, which the CPU makes from a Texture and the GPU from its uploaded copy.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "core/hd.h"
#include "scene/scene.h"

namespace facet {

// UV derivatives with respect to one pixel step in x and in y.
struct UvGradient {
  glm::vec2 dx{0.0f}, dy{0.0f};
};

struct TextureLevelView {
  const glm::vec4* texels = nullptr;  // rows bottom first, as TextureLevel
  int width = 0, height = 0;
};

// A 65535² texture (the largest --max-texture-size allows) has 16 levels.
constexpr int kMaxMipLevels = 16;

struct TextureView {
  TextureLevelView levels[kMaxMipLevels];
  int level_count = 0;
  bool has_alpha = false;
};

// The view of a loaded texture; valid while the texture is neither changed nor destroyed.
TextureView texture_view(const Texture& texture);
// The views of all `textures`, into `views` (resized; its storage is kept between frames).
void make_texture_views(const std::vector<Texture>& textures, std::vector<TextureView>& views);

namespace sampling_detail {

FACET_HD inline int wrap(int i, int size) {
  int m = i % size;
  return m < 0 ? m + size : m;
}

// floor(x) as an int that wraps to the same texel of a `size`-texel axis, for any float: a uv
// may be huge (1e38 in a file) or, from a degenerate interpolation, infinite or NaN, where the
// plain conversion is undefined. Past 2^30 a float is a whole number and fmod is exact, so the
// wrapped texel is still the exact one; NaN and ±inf take texel 0.
FACET_HD inline int floor_texel(float x, int size) {
  // Below 2^30 no float lies within 1 of -2^30, so |x| < 2^30 exactly when |⌊x⌋| < 2^30.
  if (std::abs(x) < 1073741824.0f) return floor_to_int(x);
  float f = std::floor(x);
  f = std::isfinite(f) ? std::fmod(f, float(size)) : 0.0f;
  return int(f);
}

// ⌊x⌋ as a float: std::floor's value, by floor_to_int where |x| < 2^30, where it is exact.
FACET_HD inline float floor_float(float x) {
  return std::abs(x) < 1073741824.0f ? float(floor_to_int(x)) : std::floor(x);
}

}  // namespace sampling_detail

FACET_HD inline glm::vec4 sample_nearest(const TextureLevelView& level, glm::vec2 uv) {
  using namespace sampling_detail;
  const int i = wrap(floor_texel(uv.x * level.width, level.width), level.width);
  const int j = wrap(floor_texel(uv.y * level.height, level.height), level.height);
  return level.texels[size_t(j) * level.width + i];
}

FACET_HD inline glm::vec4 sample_bilinear(const TextureLevelView& level, glm::vec2 uv) {
  using namespace sampling_detail;
  float x = uv.x * level.width - 0.5f, y = uv.y * level.height - 0.5f;
  float fx = floor_float(x), fy = floor_float(y);
  int i = floor_texel(x, level.width), j = floor_texel(y, level.height);
  float ax = x - fx, ay = y - fy;
  // Wrap the 2×2 footprint once: its second column/row is the next texel, or texel 0 past the edge.
  const int i0 = wrap(i, level.width), j0 = wrap(j, level.height);
  const int i1 = i0 + 1 == level.width ? 0 : i0 + 1, j1 = j0 + 1 == level.height ? 0 : j0 + 1;
  const glm::vec4* row0 = &level.texels[size_t(j0) * level.width];
  const glm::vec4* row1 = &level.texels[size_t(j1) * level.width];
  glm::vec4 bottom = glm::mix(row0[i0], row0[i1], ax);
  glm::vec4 top = glm::mix(row1[i0], row1[i1], ax);
  return glm::mix(bottom, top, ay);
}

// Linear between the bilinear samples of the two levels around λ (clamped to the chain).
FACET_HD inline glm::vec4 sample_trilinear(const TextureView& texture, glm::vec2 uv, float lod) {
  // λ ≤ 0 is magnification: GL_LINEAR on the base level.
  if (!(lod > 0.0f)) return sample_bilinear(texture.levels[0], uv);
  int last = texture.level_count - 1;
  float clamped = std::min(lod, float(last));
  int lower = int(std::floor(clamped));
  int upper = std::min(lower + 1, last);
  float t = clamped - float(lower);
  glm::vec4 a = sample_bilinear(texture.levels[lower], uv);
  if (t == 0.0f) return a;
  return glm::mix(a, sample_bilinear(texture.levels[upper], uv), t);
}

// The level of detail λ = log2 ρ, ρ = max(|∂(uW,vH)/∂x|, |∂(uW,vH)/∂y|).
FACET_HD inline float texture_lod(const TextureView& texture, const UvGradient& g) {
  glm::vec2 size(float(texture.levels[0].width), float(texture.levels[0].height));
  float rho = std::max(glm::length(g.dx * size), glm::length(g.dy * size));
  return std::log2(rho);
}

// Anisotropic filtering: N = min(⌈ρmax/ρmin⌉, max_anisotropy) trilinear probes spread along the
// major axis, at λ = log2(ρmax/N).
struct AnisotropicFootprint {
  int probes = 1;
  float lod = 0.0f;
  glm::vec2 major_axis{0.0f};  // UV extent of one pixel along the major axis
};
FACET_HD inline AnisotropicFootprint anisotropic_footprint(const TextureView& texture,
                                                           const UvGradient& g,
                                                           int max_anisotropy) {
  glm::vec2 size(float(texture.levels[0].width), float(texture.levels[0].height));
  float px = glm::length(g.dx * size), py = glm::length(g.dy * size);
  float rho_max = std::max(px, py), rho_min = std::min(px, py);
  AnisotropicFootprint f;
  if (rho_min > 0.0f) {
    float ratio = std::ceil(rho_max / rho_min);
    f.probes = ratio < float(max_anisotropy) ? int(ratio) : max_anisotropy;  // NaN, inf: the most
  } else {
    f.probes = rho_max > 0.0f ? max_anisotropy : 1;
  }
  f.probes = std::max(f.probes, 1);
  f.lod = std::log2(rho_max / float(f.probes));
  f.major_axis = px >= py ? g.dx : g.dy;
  return f;
}

// Whether `filter` reads the UV gradient (the level of detail); nearest and bilinear do not.
FACET_HD inline bool filter_uses_lod(TextureFilter filter) {
  return filter == TextureFilter::kTrilinear || filter == TextureFilter::kAnisotropic;
}

FACET_HD inline glm::vec4 sample_texture(const TextureView& texture, glm::vec2 uv,
                                         const UvGradient& gradient, TextureFilter filter,
                                         int max_anisotropy) {
  switch (filter) {
    case TextureFilter::kNearest:
      return sample_nearest(texture.levels[0], uv);
    case TextureFilter::kBilinear:
      return sample_bilinear(texture.levels[0], uv);
    case TextureFilter::kTrilinear:
      return sample_trilinear(texture, uv, texture_lod(texture, gradient));
    case TextureFilter::kAnisotropic: {
      AnisotropicFootprint f = anisotropic_footprint(texture, gradient, max_anisotropy);
      glm::vec4 sum(0.0f);
      // Probes evenly spaced over the pixel's extent along the major axis, centred on uv.
      for (int i = 0; i < f.probes; ++i) {
        float offset = (float(i) + 0.5f) / float(f.probes) - 0.5f;
        sum += sample_trilinear(texture, uv + offset * f.major_axis, f.lod);
      }
      return sum / float(f.probes);
    }
  }
  return glm::vec4(1.0f);
}

}  // namespace facet
