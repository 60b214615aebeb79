// The setup stage's per-vertex work, snap_vertex (setup_triangle.h), a vector of vertices at a
// time: the same operations in the same order, each correctly rounded (no fused multiply-add,
// -ffp-contract=off), so every vertex gets the scalar function's bits.
// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/snap_simd.cpp"
#include "pipeline/snap_simd.h"

#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "pipeline/setup_triangle.h"

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void SnapVertices(const glm::vec4* clip, size_t count, const SetupParams& view,
                  SnappedVertex* out) {
  using DF = hn::ScalableTag<float>;
  using DD = hn::ScalableTag<double>;
  using DH = hn::Rebind<float, DD>;  // as many floats as DD has doubles
  const DF df;
  const DD dd;
  const DH dh;
  const hn::RebindToSigned<DD> d64;
  const size_t lanes = hn::Lanes(df), half = hn::Lanes(dd);
  constexpr size_t kMaxLanes = 16;
  HWY_DASSERT(lanes <= kMaxLanes);
  const setup_detail::ClipPlanes planes(view);
  const float width = float(view.width), height = float(view.height);
  const auto zero = hn::Zero(df), point5 = hn::Set(df, 0.5f);
  const auto gx = hn::Set(df, planes.guard[0].w), gy = hn::Set(df, planes.guard[2].w);
  const auto guard_limit = hn::Set(df, 2.0f * kGuardBandPixels);
  alignas(64) float sx[kMaxLanes], sy[kMaxLanes], sz[kMaxLanes], inv[kMaxLanes];
  alignas(64) int64_t ix[kMaxLanes], iy[kMaxLanes];
  alignas(64) uint32_t outside[kMaxLanes];
  size_t v = 0;
  for (; v + lanes <= count; v += lanes) {
    hn::Vec<DF> x, y, z, w;
    hn::LoadInterleaved4(df, &clip[v].x, x, y, z, w);
    // snap_vertex's plane tests, bit for bit (see there).
    const auto gx_w = gx * w, gy_w = gy * w;
    const hn::RebindToUnsigned<DF> du;
    auto bit = [&](hn::Mask<DF> m, int b) {
      return hn::IfThenElseZero(hn::RebindMask(du, m), hn::Set(du, 1u << b));
    };
    auto code = hn::Or(hn::Or(bit(hn::Lt(x + w, zero), 0), bit(hn::Lt(w - x, zero), 1)),
                       hn::Or(bit(hn::Lt(y + w, zero), 2), bit(hn::Lt(w - y, zero), 3)));
    code = hn::Or(code, hn::Or(bit(hn::Lt(z + w, zero), 4), bit(hn::Lt(w - z, zero), 5)));
    code = hn::Or(code, hn::Or(bit(hn::Lt(gx_w - x, zero), 6), bit(hn::Lt(x + gx_w, zero), 7)));
    code = hn::Or(code, hn::Or(bit(hn::Lt(gy_w - y, zero), 8), bit(hn::Lt(y + gy_w, zero), 9)));
    const auto finite = hn::And(hn::And(hn::IsFinite(x), hn::IsFinite(y)),
                                hn::And(hn::IsFinite(z), hn::IsFinite(w)));
    code = hn::Or(code, hn::IfThenZeroElse(hn::RebindMask(du, finite), hn::Set(du, kNotFinite)));
    // to_screen.
    const auto inv_w = hn::Set(df, 1.0f) / w;
    const auto px = ((x * inv_w) * point5 + point5) * hn::Set(df, width);
    const auto py = (point5 - (y * inv_w) * point5) * hn::Set(df, height);
    const auto representable =
        hn::And(hn::And(hn::Lt(hn::Abs(px), guard_limit), hn::Lt(hn::Abs(py), guard_limit)),
                hn::Gt(w, zero));
    code = hn::Or(
        code, hn::IfThenZeroElse(hn::RebindMask(du, representable), hn::Set(du, kUnrepresentable)));
    hn::Store(px, df, sx);
    hn::Store(py, df, sy);
    hn::Store((z * inv_w) * point5 + point5, df, sz);
    hn::Store(inv_w, df, inv);
    hn::Store(code, du, outside);
    // round_to_subpixel, in doubles.
    for (size_t h = 0; h < lanes; h += half) {
      auto round = [&](const float* from, int64_t* to) {
        const auto scaled = hn::PromoteTo(dd, hn::Load(dh, from + h)) * hn::Set(dd, kSubpixelScale);
        const auto biased = scaled + hn::IfThenElse(hn::Ge(scaled, hn::Zero(dd)), hn::Set(dd, 0.5),
                                                    hn::Set(dd, -0.5));
        const auto in_range = hn::Lt(hn::Abs(biased), hn::Set(dd, 9.0e18));
        hn::Store(hn::IfThenElseZero(hn::RebindMask(d64, in_range), hn::ConvertTo(d64, biased)),
                  d64, to + h);
      };
      round(sx, ix);
      round(sy, iy);
    }
    for (size_t lane = 0; lane < lanes; ++lane)
      out[v + lane] = {ix[lane], iy[lane], sz[lane], inv[lane], outside[lane]};
  }
  for (; v < count; ++v) out[v] = snap_vertex(clip[v], planes, view);
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace facet {

HWY_EXPORT(SnapVertices);

void snap_vertices(const glm::vec4* clip, size_t count, const SetupParams& view,
                   SnappedVertex* out) {
  HWY_DYNAMIC_DISPATCH(SnapVertices)(clip, count, view, out);
}

}  // namespace facet
#endif  // HWY_ONCE
