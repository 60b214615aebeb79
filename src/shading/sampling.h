// Texture sampling as SPEC §4 defines it (the GL rules): repeat wrap, texel centres at
// ((i+0.5)/W, (j+0.5)/H), nearest and bilinear per level, trilinear = GL_LINEAR_MIPMAP_LINEAR
// with λ = log2 ρ, and the probe scheme of EXT_texture_filter_anisotropic.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "scene/scene.h"

namespace facet {

// UV derivatives with respect to one pixel step in x and in y.
struct UvGradient {
  glm::vec2 dx{0.0f}, dy{0.0f};
};

glm::vec4 sample_nearest(const TextureLevel& level, glm::vec2 uv);
glm::vec4 sample_bilinear(const TextureLevel& level, glm::vec2 uv);
// Linear between the bilinear samples of the two levels around λ (clamped to the chain).
glm::vec4 sample_trilinear(const Texture& texture, glm::vec2 uv, float lod);

// The level of detail λ = log2 ρ, ρ = max(|∂(uW,vH)/∂x|, |∂(uW,vH)/∂y|).
float texture_lod(const Texture& texture, const UvGradient& gradient);

// Anisotropic filtering: N = min(⌈ρmax/ρmin⌉, max_anisotropy) trilinear probes spread along the
// major axis, at λ = log2(ρmax/N). Reports N and λ for tests through the out-parameters.
struct AnisotropicFootprint {
  int probes = 1;
  float lod = 0.0f;
  glm::vec2 major_axis{0.0f};  // UV extent of one pixel along the major axis
};
AnisotropicFootprint anisotropic_footprint(const Texture& texture, const UvGradient& gradient,
                                           int max_anisotropy);

glm::vec4 sample_texture(const Texture& texture, glm::vec2 uv, const UvGradient& gradient,
                         TextureFilter filter, int max_anisotropy);

}  // namespace facet
