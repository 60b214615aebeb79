// The shading equation of SPEC §5: normalised (energy-conserving) Blinn-Phong, summed over point,
// spot and directional lights, plus emission and ambient. All quantities linear RGB.
// Shared with the CUDA backend (core/hd.h): textures come as TextureViews, lights as an array,
// and the visibility V_i of SPEC §5 from a callable, so each side plugs in its own shadows.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/hd.h"
#include "scene/scene.h"
#include "shading/sampling.h"

namespace facet {

constexpr float kPi = 3.14159265358979f;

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

// Samples the material's maps at uv (colour maps are already linear in memory); `textures` is
// indexed by the material's map fields.
FACET_HD inline SurfaceSample evaluate_material(const Material& material,
                                                const TextureView* textures, glm::vec2 uv,
                                                const UvGradient& gradient, TextureFilter filter,
                                                int anisotropy) {
  SurfaceSample s;
  auto map = [&](int index) {
    if (index < 0) return glm::vec3(1.0f);
    return glm::vec3(sample_texture(textures[index], uv, gradient, filter, anisotropy));
  };
  s.albedo = material.kd * map(material.map_kd);
  s.specular =
      material.ks == glm::vec3(0.0f) ? glm::vec3(0.0f) : material.ks * map(material.map_ks);
  s.emission =
      material.ke == glm::vec3(0.0f) ? glm::vec3(0.0f) : material.ke * map(material.map_ke);
  s.shininess = material.ns;
  return s;
}

// The alpha SPEC §4 tests against 0.5: map_d (its alpha channel if it has one, else its first),
// else the alpha of map_Kd, times d.
FACET_HD inline float material_alpha(const Material& material, const TextureView* textures,
                                     glm::vec2 uv, const UvGradient& gradient, TextureFilter filter,
                                     int anisotropy) {
  float alpha = 1.0f;
  if (material.map_d >= 0) {
    const TextureView& map = textures[material.map_d];
    glm::vec4 texel = sample_texture(map, uv, gradient, filter, anisotropy);
    alpha = map.has_alpha ? texel.a : texel.r;
  } else if (material.map_kd >= 0) {
    alpha = sample_texture(textures[material.map_kd], uv, gradient, filter, anisotropy).a;
  }
  return alpha * material.d;
}

// The shading normal from a tangent-space normal map texel (linear RGB in [0,1], decoded as
// 2·rgb − 1) in the frame (T, B = w·cross(N, T), N); `bump` scales the tangent-plane part
// (MTL -bm). Falls back to n where the frame is degenerate.
FACET_HD inline glm::vec3 perturb_normal(glm::vec3 n, glm::vec4 tangent, glm::vec3 map_rgb,
                                         float bump) {
  glm::vec3 t = glm::vec3(tangent);
  t -= n * glm::dot(n, t);  // interpolation leaves T slightly off the plane of N
  float t_length = glm::length(t);
  if (!(t_length > 0.0f)) return n;
  t /= t_length;
  glm::vec3 b = (tangent.w < 0.0f ? -1.0f : 1.0f) * glm::cross(n, t);
  glm::vec3 m = map_rgb * 2.0f - 1.0f;
  glm::vec3 perturbed = t * (m.x * bump) + b * (m.y * bump) + n * m.z;
  float length = glm::length(perturbed);
  return length > 0.0f ? perturbed / length : n;
}

// The irradiance scale E_i · C_i of one light at point p, and the unit vector l towards it.
FACET_HD inline glm::vec3 light_irradiance(const Light& light, glm::vec3 position,
                                           glm::vec3& to_light) {
  if (light.type == LightType::kDirectional) {
    to_light = -light.direction;
    return light.color * light.irradiance;
  }
  glm::vec3 d = light.position - position;
  float r2 = glm::dot(d, d);
  if (r2 <= 0.0f) {
    to_light = glm::vec3(0.0f);
    return glm::vec3(0.0f);
  }
  to_light = d / std::sqrt(r2);
  // An isotropic point light of flux Φ gives irradiance Φ / (4π r²) at normal incidence.
  float e = light.power / (4.0f * kPi * r2);
  if (light.type == LightType::kSpot) {
    const float x = glm::dot(-to_light, light.direction);
    if (light.cos_inner <= light.cos_outer) {  // a hard-edged spot
      e *= x >= light.cos_inner ? 1.0f : 0.0f;
    } else {  // smoothstep(cos_outer, cos_inner, x)
      float t = std::clamp((x - light.cos_outer) / (light.cos_inner - light.cos_outer), 0.0f, 1.0f);
      e *= t * t * (3.0f - 2.0f * t);
    }
  }
  return light.color * e;
}

// L = Ke + ambient ⊙ a + Σ V_i E_i C_i [a/π + Ks (Ns+8)/(8π) max(0, n·h)^Ns] max(0, n·l).
// V_i = visibility(i, p, n); it is asked only where light i reaches p at all.
template <typename Visibility>
FACET_HD glm::vec3 shade_blinn_phong(const SurfaceSample& s, const Light* lights, int light_count,
                                     glm::vec3 ambient, Visibility&& visibility) {
  glm::vec3 radiance = s.emission + ambient * s.albedo;
  // (Ns+8)/(8π) normalises the Blinn-Phong lobe so that it reflects no more than it receives.
  float specular_norm = (s.shininess + 8.0f) / (8.0f * kPi);
  bool has_specular = s.specular != glm::vec3(0.0f);
  for (int i = 0; i < light_count; ++i) {
    glm::vec3 l;
    glm::vec3 irradiance = light_irradiance(lights[i], s.position, l);
    float n_dot_l = glm::dot(s.normal, l);
    if (n_dot_l <= 0.0f || irradiance == glm::vec3(0.0f)) continue;
    float v = visibility(i, s.position, s.normal);
    if (v == 0.0f) continue;
    irradiance *= v;
    glm::vec3 brdf = s.albedo / kPi;
    if (has_specular) {
      glm::vec3 h = l + s.to_eye;
      float h_length = glm::length(h);
      if (h_length > 0.0f) {
        float n_dot_h = std::max(0.0f, glm::dot(s.normal, h / h_length));
        brdf += s.specular * specular_norm * std::pow(n_dot_h, s.shininess);
      }
    }
    radiance += irradiance * brdf * n_dot_l;
  }
  return radiance;
}

// Shadows off: every light reaches every point it faces.
struct FullyLit {
  FACET_HD float operator()(int, glm::vec3, glm::vec3) const { return 1.0f; }
};

}  // namespace facet
