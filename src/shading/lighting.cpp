#include "shading/lighting.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace facet {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float smoothstep(float edge0, float edge1, float x) {
  if (edge1 <= edge0) return x >= edge1 ? 1.0f : 0.0f;  // a hard-edged spot
  float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

SurfaceSample evaluate_material(const Material& material, const std::vector<Texture>& textures,
                                glm::vec2 uv, const UvGradient& gradient, TextureFilter filter,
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

float material_alpha(const Material& material, const std::vector<Texture>& textures, glm::vec2 uv,
                     const UvGradient& gradient, TextureFilter filter, int anisotropy) {
  float alpha = 1.0f;
  if (material.map_d >= 0) {
    const Texture& map = textures[material.map_d];
    glm::vec4 texel = sample_texture(map, uv, gradient, filter, anisotropy);
    alpha = map.has_alpha ? texel.a : texel.r;
  } else if (material.map_kd >= 0) {
    alpha = sample_texture(textures[material.map_kd], uv, gradient, filter, anisotropy).a;
  }
  return alpha * material.d;
}

glm::vec3 perturb_normal(glm::vec3 n, glm::vec4 tangent, glm::vec3 map_rgb, float bump) {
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

glm::vec3 light_irradiance(const Light& light, glm::vec3 position, glm::vec3& to_light) {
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
  if (light.type == LightType::kSpot)
    e *= smoothstep(light.cos_outer, light.cos_inner, glm::dot(-to_light, light.direction));
  return light.color * e;
}

glm::vec3 shade_blinn_phong(const SurfaceSample& s, const std::vector<Light>& lights,
                            glm::vec3 ambient, const ShadowSource* shadows) {
  glm::vec3 radiance = s.emission + ambient * s.albedo;
  // (Ns+8)/(8π) normalises the Blinn-Phong lobe so that it reflects no more than it receives.
  float specular_norm = (s.shininess + 8.0f) / (8.0f * kPi);
  bool has_specular = s.specular != glm::vec3(0.0f);
  for (size_t i = 0; i < lights.size(); ++i) {
    glm::vec3 l;
    glm::vec3 irradiance = light_irradiance(lights[i], s.position, l);
    float n_dot_l = glm::dot(s.normal, l);
    if (n_dot_l <= 0.0f || irradiance == glm::vec3(0.0f)) continue;
    if (shadows) {
      float visibility = shadows->visibility(i, s.position, s.normal);
      if (visibility == 0.0f) continue;
      irradiance *= visibility;
    }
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

}  // namespace facet
