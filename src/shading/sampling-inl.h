// The lane-wise sibling of sampling.h for the shade stage's SIMD path: nearest, bilinear and
// trilinear lookups of a texture's rgb, a vector of uvs at a time, each as the scalar function
// finds its texels and weights (tests/shading/test_lanes.cpp holds them to it on every target).
// Lanes whose texel coordinates are 2^23 or more, or not finite, are flagged `far`: the caller
// samples those with the scalar functions, which handle any float.
// Included once per target (Highway's per-target include guard, as core/lanes-inl.h).
#if defined(FACET_SHADING_SAMPLING_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FACET_SHADING_SAMPLING_INL_H_
#undef FACET_SHADING_SAMPLING_INL_H_
#else
#define FACET_SHADING_SAMPLING_INL_H_
#endif

#include <hwy/highway.h>

#include "core/lanes-inl.h"
#include "hwy/cache_control.h"
#include "hwy/contrib/math/math-inl.h"
#include "shading/sampling.h"

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {

// sampling_detail::wrap of floor_texel: i mod size, in [0, size), of whole-number floats below
// 2^23 in magnitude: the quotient's rounding can leave the remainder one `size` out, which the
// two selects put back.
HWY_INLINE VI wrap(DF df, VF i, float size) {
  const VF s = hn::Set(df, size);
  VF r = i - hn::Floor(i / s) * s;
  r = hn::IfThenElse(hn::Lt(r, hn::Zero(df)), r + s, r);
  r = hn::IfThenElse(hn::Ge(r, s), r - s, r);
  return hn::ConvertTo(DI(), r);
}

// The texels a nearest or bilinear lookup of `level` at uv reads, as sample_nearest and
// sample_bilinear find them, and the bilinear weights.
struct TexelTaps {
  VI i0, i1, j0, j1;  // columns and rows, wrapped onto the level
  VF ax, ay;          // the bilinear fractions
  MF far;
};
HWY_INLINE TexelTaps texel_taps(DF df, const TextureLevelView& level, TextureFilter filter, VF u,
                                VF v) {
  const DI di;
  const float width = float(level.width), height = float(level.height);
  const VF limit = hn::Set(df, 8388608.0f);
  VF x = u * hn::Set(df, width), y = v * hn::Set(df, height);
  if (filter == TextureFilter::kBilinear) {
    x = x - hn::Set(df, 0.5f);
    y = y - hn::Set(df, 0.5f);
  }
  const MF near = hn::And(hn::Lt(hn::Abs(x), limit), hn::Lt(hn::Abs(y), limit));
  TexelTaps taps;
  taps.far = hn::Not(near);
  x = hn::IfThenElseZero(near, x);
  y = hn::IfThenElseZero(near, y);
  const VF fx = hn::Floor(x), fy = hn::Floor(y);
  taps.i0 = wrap(df, fx, width);
  taps.j0 = wrap(df, fy, height);
  const VI one = hn::Set(di, 1);
  const VI w = hn::Set(di, level.width), h = hn::Set(di, level.height);
  taps.i1 = hn::IfThenZeroElse(hn::Eq(hn::Add(taps.i0, one), w), hn::Add(taps.i0, one));
  taps.j1 = hn::IfThenZeroElse(hn::Eq(hn::Add(taps.j0, one), h), hn::Add(taps.j0, one));
  taps.ax = x - fx;
  taps.ay = y - fy;
  return taps;
}

// Index of texel (i, j)'s channel c in the level's floats.
HWY_INLINE VI texel_index(const TextureLevelView& level, VI i, VI j, int c) {
  const DI di;
  return hn::Add(hn::ShiftLeft<2>(hn::Add(hn::Mul(j, hn::Set(di, level.width)), i)),
                 hn::Set(di, c));
}

// Starts loading the rows the taps read into the cache. A minified map's texels are cache misses,
// pixel after pixel; asked for as soon as uv is known, they arrive while the caller does other
// work, where the gathers would otherwise wait for them.
HWY_INLINE void prefetch_taps(DF df, const TextureLevelView& level, TextureFilter filter,
                              const TexelTaps& taps) {
  alignas(64) int32_t rows[2][kMaxLanes];
  hn::Store(texel_index(level, taps.i0, taps.j0, 0), DI(), rows[0]);
  hn::Store(texel_index(level, taps.i0, taps.j1, 0), DI(), rows[1]);
  const int row_count = filter == TextureFilter::kBilinear ? 2 : 1;
  const float* texels = &level.texels[0].x;
  for (int r = 0; r < row_count; ++r)
    for (size_t lane = 0; lane < hn::Lanes(df); ++lane) hwy::Prefetch(texels + rows[r][lane]);
}

// The rgb of sample_nearest or sample_bilinear (by `filter`) from the taps texel_taps found.
HWY_INLINE V3 sample_taps(DF df, const TextureLevelView& level, TextureFilter filter,
                          const TexelTaps& taps) {
  const float* texels = &level.texels[0].x;
  auto fetch = [&](VI i, VI j, int c) {
    return hn::GatherIndex(df, texels, texel_index(level, i, j, c));
  };
  if (filter == TextureFilter::kNearest)
    return {fetch(taps.i0, taps.j0, 0), fetch(taps.i0, taps.j0, 1), fetch(taps.i0, taps.j0, 2)};
  // glm::mix(a, b, t) = a·(1 − t) + b·t, per channel.
  const VF bx = hn::Set(df, 1.0f) - taps.ax, by = hn::Set(df, 1.0f) - taps.ay;
  VF rgb[3];
  for (int c = 0; c < 3; ++c) {
    const VF bottom = fetch(taps.i0, taps.j0, c) * bx + fetch(taps.i1, taps.j0, c) * taps.ax;
    const VF top = fetch(taps.i0, taps.j1, c) * bx + fetch(taps.i1, taps.j1, c) * taps.ax;
    rgb[c] = bottom * by + top * taps.ay;
  }
  return {rgb[0], rgb[1], rgb[2]};
}

// texture_lod: λ = log2 ρ, ρ = max(|∂(uW,vH)/∂x|, |∂(uW,vH)/∂y|), from the uv derivatives
// (in their x and y).
HWY_INLINE VF texture_lod(DF df, const TextureView& texture, V3 uv_dx, V3 uv_dy) {
  const VF w = hn::Set(df, float(texture.levels[0].width));
  const VF h = hn::Set(df, float(texture.levels[0].height));
  auto length = [&](V3 g) {
    const VF x = g.x * w, y = g.y * h;
    return hn::Sqrt(x * x + y * y);
  };
  return hn::Log2(df, hn::Max(length(uv_dx), length(uv_dy)));
}

// sample_trilinear's rgb at λ = lod: GL_LINEAR on level 0 where λ ≤ 0 (or NaN), else the
// bilinear samples of the two levels around λ (clamped to the chain) mixed by its fraction.
// Lanes may sit on different levels: each level the vector needs is sampled for all lanes and
// kept where it is a lane's lower or upper level. Sets `far` for the lanes too far for
// texel_taps on either of their levels.
HWY_INLINE V3 sample_trilinear(DF df, const TextureView& texture, VF u, VF v, VF lod, MF& far) {
  const DI di;
  const MF minified = hn::Gt(lod, hn::Zero(df));  // false for NaN
  const int last = texture.level_count - 1;
  const VF clamped = hn::IfThenElseZero(minified, hn::Min(lod, hn::Set(df, float(last))));
  const VF lower_f = hn::Floor(clamped);
  const VF t = clamped - lower_f;
  const VI lower = hn::ConvertTo(di, lower_f);
  const VI upper = hn::Min(hn::Add(lower, hn::Set(di, 1)), hn::Set(di, last));
  const int first_level = hn::GetLane(hn::MinOfLanes(di, lower));
  const int last_level = hn::GetLane(hn::MaxOfLanes(di, upper));
  V3 a{}, b{};
  far = hn::FirstN(df, 0);
  for (int level = first_level; level <= last_level; ++level) {
    const MF is_lower = hn::RebindMask(df, hn::Eq(lower, hn::Set(di, level)));
    const MF is_upper = hn::RebindMask(df, hn::Eq(upper, hn::Set(di, level)));
    const TexelTaps taps = texel_taps(df, texture.levels[level], TextureFilter::kBilinear, u, v);
    const V3 rgb = sample_taps(df, texture.levels[level], TextureFilter::kBilinear, taps);
    far = hn::Or(far, hn::And(hn::Or(is_lower, is_upper), taps.far));
    a = select(is_lower, rgb, a);
    b = select(is_upper, rgb, b);
  }
  // glm::mix(a, b, t) = a·(1 − t) + b·t; t = 0 takes a alone, as sample_trilinear does.
  const V3 mixed = a * (hn::Set(df, 1.0f) - t) + b * t;
  return select(hn::Eq(t, hn::Zero(df)), a, mixed);
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#endif  // FACET_SHADING_SAMPLING_INL_H_
