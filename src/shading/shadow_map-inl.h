// The lane-wise sibling of shadow_map.h for the shade stage's SIMD path: the lookup point and
// the 3×3 PCF visibility of a vector of surface points, as shadow_lookup_point and
// shadow_visibility compute them (tests/shading/test_lanes.cpp holds them to it on every
// target). The taps are read by gathers when all nine lie on the point's face; a block across a
// face's edge (a cube's taps continue onto the next face) takes the scalar lookup for its lane.
// Included once per target (Highway's per-target include guard, as core/lanes-inl.h).
#if defined(FACET_SHADING_SHADOW_MAP_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FACET_SHADING_SHADOW_MAP_INL_H_
#undef FACET_SHADING_SHADOW_MAP_INL_H_
#else
#define FACET_SHADING_SHADOW_MAP_INL_H_
#endif

#include <hwy/highway.h>

#include "core/lanes-inl.h"
#include "shading/shadow_map.h"

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {

// shadow_lookup_point: p moved off the surface along its unit normal n by half a texel, most
// where the light grazes; lanes not `active` are left at p.
HWY_INLINE V3 shadow_lookup_point(DF df, const ShadowMapView& map, V3 p, V3 n, MF active) {
  V3 l;
  VF texel = hn::Set(df, map.texel_size);
  MF moved = active;
  if (map.type == LightType::kDirectional) {
    const glm::vec3 forward = map.faces[0].forward;
    l = splat(df, -forward);
  } else {
    const V3 d = splat(df, map.light_position) - p;
    const VF distance = hn::Sqrt(dot(d, d));
    moved = hn::And(moved, hn::Gt(distance, hn::Zero(df)));
    l = d * (hn::Set(df, 1.0f) / distance);
    texel = texel * distance;
  }
  const VF cos_angle = hn::Min(hn::Max(dot(n, l), hn::Set(df, -1.0f)), hn::Set(df, 1.0f));
  const VF sin_angle = hn::Sqrt(hn::Set(df, 1.0f) - cos_angle * cos_angle);
  return select(moved, p + n * ((hn::Set(df, kShadowNormalOffset) * texel) * sin_angle), p);
}

// shadow_detail::cube_face_of the directions d: the face (0..5, +X −X +Y −Y +Z −Z) each points
// into.
HWY_INLINE VI cube_face_of(DF df, V3 d) {
  const DI di;
  const VF ax = hn::Abs(d.x), ay = hn::Abs(d.y), az = hn::Abs(d.z);
  const MF x_major = hn::And(hn::Ge(ax, ay), hn::Ge(ax, az));
  const MF y_major = hn::Ge(ay, az);
  const VI one = hn::Set(di, 1);
  auto pick = [&](VF coordinate, int positive) {
    return hn::Add(hn::Set(di, positive),
                   hn::IfThenElseZero(hn::RebindMask(di, hn::Lt(coordinate, hn::Zero(df))), one));
  };
  return hn::IfThenElse(hn::RebindMask(di, x_major), pick(d.x, 0),
                        hn::IfThenElse(hn::RebindMask(di, y_major), pick(d.y, 2), pick(d.z, 4)));
}

// shadow_visibility of the lookup points q (shadow_lookup_point's) where `active`; 1 elsewhere.
HWY_INLINE VF shadow_visibility(DF df, const ShadowMapView& map, V3 q, MF active) {
  const DI di;
  const VI face = map.type == LightType::kPoint
                      ? cube_face_of(df, q - splat(df, map.light_position))
                      : hn::Zero(di);
  const int size = map.size;
  const VF size_f = hn::Set(df, float(size)), half = hn::Set(df, 0.5f);
  VF visibility = hn::Set(df, 1.0f);
  MF scalar = hn::FirstN(df, 0);
  for (int f = 0; f < map.face_count; ++f) {
    const MF in_face = hn::And(active, hn::RebindMask(df, hn::Eq(face, hn::Set(di, f))));
    if (hn::AllFalse(df, in_face)) continue;
    const ShadowFaceView& view = map.faces[f];
    // glm's mat4 · vec4: (m0·x + m1·y) + (m2·z + m3·1).
    const glm::mat4& m = view.view_projection;
    VF c[4];
    for (int r = 0; r < 4; ++r)
      c[r] = (hn::Set(df, m[0][r]) * q.x + hn::Set(df, m[1][r]) * q.y) +
             (hn::Set(df, m[2][r]) * q.z + hn::Set(df, m[3][r]));
    const VF inv_w = hn::Set(df, 1.0f) / c[3];
    const VF px = (c[0] * inv_w * half + half) * size_f;
    const VF py = (half - c[1] * inv_w * half) * size_f;
    const VF depth = c[2] * inv_w * half + half;
    const VF far_off = hn::Set(df, 1073741824.0f);
    MF on_map = hn::And(hn::Gt(c[3], hn::Zero(df)),
                        hn::And(hn::Lt(hn::Abs(px), far_off), hn::Lt(hn::Abs(py), far_off)));
    on_map = hn::And(in_face, hn::And(on_map, hn::Le(depth, hn::Set(df, 1.0f))));
    // Lanes off the map (or behind the light) stay lit.
    const VI ci = hn::ConvertTo(di, hn::Floor(hn::IfThenElseZero(on_map, px)));
    const VI cj = hn::ConvertTo(di, hn::Floor(hn::IfThenElseZero(on_map, py)));
    const VI one = hn::Set(di, 1);
    const VI i0 = hn::Sub(ci, one), i2 = hn::Add(ci, one), j0 = hn::Sub(cj, one),
             j2 = hn::Add(cj, one);
    static_assert(kShadowTile == 64, "tile of a texel: >> 6, and its place in the tile: & 63");
    // Where texel (i, j) is stored: its tile's first texel (tile_offset: an undrawn tile reads
    // the extra tile of depth 1, which any lookup finds lit), then its place in the tile.
    const VI mask63 = hn::Set(di, 63), tiles_x = hn::Set(di, view.tiles_x);
    auto tile_of = [&](VI i, VI j) {
      return hn::Add(hn::Mul(hn::ShiftRight<6>(j), tiles_x), hn::ShiftRight<6>(i));
    };
    auto in_tile = [&](VI i, VI j) {
      return hn::Add(hn::ShiftLeft<6>(hn::And(j, mask63)), hn::And(i, mask63));
    };
    const auto on_map_block =
        hn::And(hn::And(hn::Gt(i0, hn::Set(di, -1)), hn::Gt(j0, hn::Set(di, -1))),
                hn::And(hn::Lt(i2, hn::Set(di, size)), hn::Lt(j2, hn::Set(di, size))));
    // All nine taps on the map: read here. Taps beyond the face's edge: the scalar lookup.
    const MF gathered = hn::And(on_map, hn::RebindMask(df, on_map_block));
    scalar = hn::Or(scalar, hn::AndNot(gathered, on_map));
    if (hn::AllFalse(df, gathered)) continue;
    // The block lies in at most four tiles, those of its corners (one, mostly: 16 lanes rarely
    // all miss a tile edge, so one path serves both). Each tap reads the tile of its column and
    // row, as lit() does.
    const auto read = hn::RebindMask(di, gathered);
    auto corner_offset = [&](VI i, VI j) {
      return hn::GatherIndex(di, view.tile_offset, hn::IfThenElseZero(read, tile_of(i, j)));
    };
    const VI offset[2][2] = {{corner_offset(i0, j0), corner_offset(i2, j0)},
                             {corner_offset(i0, j2), corner_offset(i2, j2)}};
    const VI column_tile = hn::ShiftRight<6>(i0), row_tile = hn::ShiftRight<6>(j0);
    const VF unit = hn::Set(df, 1.0f);
    VF count = hn::Zero(df);
    for (int dj = 0; dj < 3; ++dj) {
      const VI j = hn::Add(j0, hn::Set(di, dj));
      const auto lower = hn::Eq(hn::ShiftRight<6>(j), row_tile);  // the block's first tile row
      const VI left = hn::IfThenElse(lower, offset[0][0], offset[1][0]);
      const VI right = hn::IfThenElse(lower, offset[0][1], offset[1][1]);
      for (int di_ = 0; di_ < 3; ++di_) {
        const VI i = hn::Add(i0, hn::Set(di, di_));
        const VI tile = hn::IfThenElse(hn::Eq(hn::ShiftRight<6>(i), column_tile), left, right);
        const VF tap =
            hn::GatherIndex(df, view.depth, hn::IfThenElseZero(read, hn::Add(tile, in_tile(i, j))));
        count = count + hn::IfThenElseZero(hn::Ge(tap, depth), unit);
      }
    }
    // The count of lit taps over 9, as shadow_visibility.
    visibility = hn::IfThenElse(gathered, count / hn::Set(df, 9.0f), visibility);
  }
  if (!hn::AllFalse(df, scalar)) {
    alignas(64) float qx[kMaxLanes], qy[kMaxLanes], qz[kMaxLanes], v[kMaxLanes];
    hn::Store(q.x, df, qx);
    hn::Store(q.y, df, qy);
    hn::Store(q.z, df, qz);
    hn::Store(visibility, df, v);
    alignas(64) int32_t take[kMaxLanes];
    hn::Store(hn::VecFromMask(di, hn::RebindMask(di, scalar)), di, take);
    for (size_t lane = 0; lane < hn::Lanes(df); ++lane)
      if (take[lane]) v[lane] = shadow_visibility(map, glm::vec3(qx[lane], qy[lane], qz[lane]));
    visibility = hn::Load(df, v);
  }
  return visibility;
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#endif  // FACET_SHADING_SHADOW_MAP_INL_H_
