// The lane-wise sibling of lighting.h for the shade stage's SIMD path (pipeline/shade_simd.cpp):
// the same functions, a vector of surface points at a time, each written step for step as the
// scalar one (tests/shading/test_lanes.cpp holds them to it on every SIMD target).
// Included once per target (Highway's per-target include guard, as core/lanes-inl.h).
#if defined(FACET_SHADING_LIGHTING_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FACET_SHADING_LIGHTING_INL_H_
#undef FACET_SHADING_LIGHTING_INL_H_
#else
#define FACET_SHADING_LIGHTING_INL_H_
#endif

#include <hwy/highway.h>

#include "core/lanes-inl.h"
#include "hwy/contrib/math/math-inl.h"
#include "shading/lighting.h"

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {

// std::pow(x, e) for x ≥ 0. A whole exponent up to 1024 (Blinn-Phong's usual Ns) by repeated
// squaring, within a few ulp per multiply; any other as exp(e · log x) to a few ulp (Highway's
// contrib/math). 0^e is 0, and 1 for e = 0, as std::pow has them.
HWY_INLINE VF pow(DF df, VF x, float e) {
  if (e >= 1.0f && e <= 1024.0f && e == float(int(e))) {
    VF result = hn::Set(df, 1.0f), square = x;
    for (int bits = int(e);;) {
      if (bits & 1) result = result * square;
      bits >>= 1;
      if (bits == 0) return result;
      square = square * square;
    }
  }
  const VF positive = hn::Exp(df, hn::Log(df, hn::Max(x, hn::Set(df, 1e-30f))) * hn::Set(df, e));
  return hn::IfThenElse(hn::Gt(x, hn::Zero(df)), positive, hn::Set(df, e == 0.0f ? 1.0f : 0.0f));
}

// light_irradiance: E_i · C_i of `light` at each position, and the unit l towards it, where
// `reaches` is set; where it is not (a position at a point light's own), the scalar function
// returns zero, and these lanes hold no meaningful value.
HWY_INLINE V3 light_irradiance(DF df, const Light& light, V3 position, V3& to_light, MF& reaches) {
  reaches = hn::FirstN(df, hn::Lanes(df));
  if (light.type == LightType::kDirectional) {
    to_light = splat(df, -light.direction);
    return splat(df, light.color * light.irradiance);
  }
  const V3 d = splat(df, light.position) - position;
  const VF r2 = dot(d, d);
  reaches = hn::Gt(r2, hn::Zero(df));
  to_light = d * (hn::Set(df, 1.0f) / hn::Sqrt(r2));
  VF e = hn::Set(df, light.power) / (hn::Set(df, 4.0f * kPi) * r2);
  if (light.type == LightType::kSpot) {
    const VF x = dot({hn::Neg(to_light.x), hn::Neg(to_light.y), hn::Neg(to_light.z)},
                     splat(df, light.direction));
    if (light.cos_inner <= light.cos_outer) {
      e = hn::IfThenElseZero(hn::Ge(x, hn::Set(df, light.cos_inner)), e);
    } else {
      const VF t = hn::Min(hn::Max((x - hn::Set(df, light.cos_outer)) /
                                       hn::Set(df, light.cos_inner - light.cos_outer),
                                   hn::Zero(df)),
                           hn::Set(df, 1.0f));
      e = e * (t * t * (hn::Set(df, 3.0f) - hn::Set(df, 2.0f) * t));
    }
  }
  return splat(df, light.color) * e;
}

// shade_blinn_phong's sum over the lights, split in two: Σ V E (n·l) for the diffuse term and
// Σ V E lobe (n·l) for the specular one, so that a caller can sample the albedo after the lights
// (blinn_phong_radiance adds them up) and the cache misses of its texture and of the shadow
// lookups are in flight at once. visibility(i, p, n, active) gives V_i where `active` (light i
// reaches a point it faces); with shadows off it returns 1, which the compiler folds away.
struct BlinnPhongSums {
  V3 diffuse, specular;
};
template <typename Visibility>
HWY_INLINE BlinnPhongSums blinn_phong_sums(DF df, V3 position, V3 normal, V3 to_eye, glm::vec3 ks,
                                           float ns, const Light* lights, int light_count,
                                           Visibility&& visibility) {
  const float specular_norm = (ns + 8.0f) / (8.0f * kPi);
  const bool has_specular = ks != glm::vec3(0.0f);
  BlinnPhongSums sums{splat(df, glm::vec3(0.0f)), splat(df, glm::vec3(0.0f))};
  for (int i = 0; i < light_count; ++i) {
    V3 to_light;
    MF reaches;
    V3 irradiance = light_irradiance(df, lights[i], position, to_light, reaches);
    const VF n_dot_l = dot(normal, to_light);
    const MF lit_anything =
        hn::Or(hn::Or(hn::Ne(irradiance.x, hn::Zero(df)), hn::Ne(irradiance.y, hn::Zero(df))),
               hn::Ne(irradiance.z, hn::Zero(df)));
    MF active = hn::And(reaches, hn::And(hn::Gt(n_dot_l, hn::Zero(df)), lit_anything));
    if (hn::AllFalse(df, active)) continue;
    const VF v = visibility(i, position, normal, active);
    active = hn::And(active, hn::Ne(v, hn::Zero(df)));
    irradiance = irradiance * v;
    const V3 received = irradiance * n_dot_l;
    sums.diffuse = select(active, sums.diffuse + received, sums.diffuse);
    if (has_specular) {
      const V3 h = to_light + to_eye;
      const VF h_length = hn::Sqrt(dot(h, h));
      const MF has_half = hn::Gt(h_length, hn::Zero(df));
      const VF n_dot_h = hn::Max(hn::Zero(df), dot(normal, h * (hn::Set(df, 1.0f) / h_length)));
      const V3 lobe = splat(df, ks * specular_norm) * pow(df, n_dot_h, ns);
      sums.specular =
          select(hn::And(active, has_half), sums.specular + received * lobe, sums.specular);
    }
  }
  return sums;
}

// L = Ke + ambient ⊙ a + (a/π) ⊙ Σ_diffuse + Σ_specular: shade_blinn_phong's radiance.
HWY_INLINE V3 blinn_phong_radiance(DF df, glm::vec3 emission, glm::vec3 ambient, V3 albedo,
                                   const BlinnPhongSums& sums) {
  return (splat(df, emission) + splat(df, ambient) * albedo) +
         (albedo * hn::Set(df, 1.0f / kPi)) * sums.diffuse + sums.specular;
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#endif  // FACET_SHADING_LIGHTING_INL_H_
