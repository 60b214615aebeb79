// The shading equation of SPEC §5: normalised (energy-conserving) Blinn-Phong, summed over point,
// spot and directional lights, plus emission and ambient. All quantities linear RGB.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "scene/scene.h"
#include "shading/sampling.h"
#include "shading/shadow_map.h"

namespace facet {

// A surface point with its material already evaluated (textures sampled).
struct SurfaceSample {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f, 1.0f, 0.0f};  // unit, facing the viewer's side for back faces
  glm::vec3 to_eye{0.0f, 0.0f, 1.0f};  // unit vector v
  glm::vec3 albedo{0.0f};              // a = Kd ⊙ map_Kd
  glm::vec3 specular{0.0f};            // Ks ⊙ map_Ks
  glm::vec3 emission{0.0f};            // Ke ⊙ map_Ke
  float shininess = 1.0f;              // Ns
};

// Samples the material's maps at uv (colour maps are already linear in memory).
SurfaceSample evaluate_material(const Material& material, const std::vector<Texture>& textures,
                                glm::vec2 uv, const UvGradient& gradient, TextureFilter filter,
                                int anisotropy);

// The alpha SPEC §4 tests against 0.5: map_d (its alpha channel if it has one, else its first),
// else the alpha of map_Kd, times d.
float material_alpha(const Material& material, const std::vector<Texture>& textures, glm::vec2 uv,
                     const UvGradient& gradient, TextureFilter filter, int anisotropy);

// The shading normal from a tangent-space normal map texel (linear RGB in [0,1], decoded as
// 2·rgb − 1) in the frame (T, B = w·cross(N, T), N); `bump` scales the tangent-plane part
// (MTL -bm). Falls back to n where the frame is degenerate.
glm::vec3 perturb_normal(glm::vec3 n, glm::vec4 tangent, glm::vec3 map_rgb, float bump);

// The irradiance scale E_i · C_i of one light at point p, and the unit vector l towards it.
glm::vec3 light_irradiance(const Light& light, glm::vec3 position, glm::vec3& to_light);

// L = Ke + ambient ⊙ a + Σ V_i E_i C_i [a/π + Ks (Ns+8)/(8π) max(0, n·h)^Ns] max(0, n·l).
// V_i comes from `shadows` when given, else V_i = 1 (shadows off).
glm::vec3 shade_blinn_phong(const SurfaceSample& surface, const std::vector<Light>& lights,
                            glm::vec3 ambient, const ShadowSource* shadows);

}  // namespace facet
