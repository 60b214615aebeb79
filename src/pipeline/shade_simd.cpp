// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/shade_simd.cpp"
#include "pipeline/shade_simd.h"

#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "hwy/cache_control.h"
#include "hwy/contrib/math/math-inl.h"

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using MF = hn::Mask<DF>;

constexpr int kMaxLanes = 16;  // AVX-512's floats; narrower targets use the first lanes
static_assert(HWY_LANES(float) <= kMaxLanes, "the staging arrays hold one vector");

struct V3 {
  VF x, y, z;
};
HWY_INLINE V3 splat(DF df, glm::vec3 v) {
  return {hn::Set(df, v.x), hn::Set(df, v.y), hn::Set(df, v.z)};
}
HWY_INLINE V3 operator+(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
HWY_INLINE V3 operator-(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
HWY_INLINE V3 operator*(V3 a, V3 b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
HWY_INLINE V3 operator*(V3 a, VF s) {
  return {a.x * s, a.y * s, a.z * s};
}
HWY_INLINE V3 operator/(V3 a, VF s) {
  return {a.x / s, a.y / s, a.z / s};
}
// glm's order: (x + y) + z.
HWY_INLINE VF dot(V3 a, V3 b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
HWY_INLINE V3 select(MF m, V3 a, V3 b) {
  return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}

// x^e for x ≥ 0. A whole exponent up to 1024 (Blinn-Phong's usual ns) by repeated squaring,
// within a few ulp per multiply; any other as exp(e · log x) to a few ulp (Highway's
// contrib/math). 0^e is 0, and 1 for e = 0, as std::pow has them.
HWY_INLINE VF power(DF df, VF x, float e) {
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

// Per lane, what the lane's triangle gives its barycentrics and attributes. The lanes of a
// vector are fragments in pixel order, and neighbouring pixels mostly see one triangle: each run
// of lanes with one triangle takes that triangle's values by a broadcast and a blend, where
// writing them lane by lane to memory and loading the vectors back would stall every vector on
// the store forwarding (it was half the stage's time).
struct LaneTriangles {
  VF edge[3];                 // E_k at the run's first pixel centre (exact in int64, then rounded)
  VF edge_dx[3], edge_dy[3];  // ∂E_k per pixel step in x and y (TriangleSetup a, b · 256)
  VF run_x, run_y;            // the run's first pixel, in the tile
  VF inv_area2;               // 1 / (2·area), in the same subpixel² units
  VF inv_w[3];                // 1/w of the piece's vertices
  VF bw[3][3];                // the piece's vertices in the source triangle, times their 1/w
  VI vertex[3];
  VF facing;  // -1 for a back face (lit from the side the viewer sees)
};

// b0·a[v0] + b1·a[v1] + b2·a[v2] for a vec3 (or, with `components` 2, vec2) attribute, as
// interpolate_vertex does, gathering the three vertices' components.
HWY_INLINE V3 interpolate(DF df, const float* attribute, int components, const VI* vertex,
                          const VF* b) {
  const DI di;
  VI first[3];  // each vertex's first component
  for (int k = 0; k < 3; ++k) first[k] = hn::Mul(vertex[k], hn::Set(di, components));
  VF out[3];
  for (int c = 0; c < components; ++c) {
    VF sum;
    for (int k = 0; k < 3; ++k) {
      const VF term = b[k] * hn::GatherIndex(df, attribute, hn::Add(first[k], hn::Set(di, c)));
      sum = k == 0 ? term : sum + term;
    }
    out[c] = sum;
  }
  return {out[0], out[1], components == 3 ? out[2] : hn::Zero(df)};
}

// i mod size, in [0, size), of whole-number floats below 2^23 in magnitude: the quotient's
// rounding can leave the remainder one `size` out, which the two selects put back.
HWY_INLINE VI wrap(DF df, VF i, float size) {
  const VF s = hn::Set(df, size);
  VF r = i - hn::Floor(i / s) * s;
  r = hn::IfThenElse(hn::Lt(r, hn::Zero(df)), r + s, r);
  r = hn::IfThenElse(hn::Ge(r, s), r - s, r);
  return hn::ConvertTo(DI(), r);
}

// The texels a nearest or bilinear lookup of the diffuse map at uv reads, as sample_texture
// finds them, and the bilinear weights. Lanes whose texel coordinates are 2^23 or more (or not
// finite) are set in `far`, for the scalar sampler.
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
// pixel after pixel; asked for as soon as uv is known, they arrive while the lights are
// evaluated, where the gathers would otherwise wait for them.
HWY_INLINE void prefetch_taps(DF df, const TextureLevelView& level, TextureFilter filter,
                              const TexelTaps& taps) {
  alignas(64) int32_t rows[2][kMaxLanes];
  hn::Store(texel_index(level, taps.i0, taps.j0, 0), DI(), rows[0]);
  const int row_count = filter == TextureFilter::kBilinear ? 2 : 1;
  if (row_count == 2) hn::Store(texel_index(level, taps.i0, taps.j1, 0), DI(), rows[1]);
  const float* texels = &level.texels[0].x;
  for (int r = 0; r < row_count; ++r)
    for (size_t lane = 0; lane < hn::Lanes(df); ++lane) hwy::Prefetch(texels + rows[r][lane]);
}

// The rgb the taps give, as sample_texture with a nearest or bilinear filter.
HWY_INLINE V3 fetch_rgb(DF df, const TextureLevelView& level, TextureFilter filter,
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

// sample_trilinear at λ = texture_lod: GL_LINEAR on level 0 where λ ≤ 0 (or NaN), else the
// bilinear samples of the two levels around λ (clamped to the chain) mixed by its fraction.
// Lanes may sit on different levels: each level the vector needs is sampled for all lanes and
// kept where it is a lane's lower or upper level. Lanes too far for texel_taps set `far`.
HWY_INLINE V3 sample_trilinear_rgb(DF df, const TextureView& texture, VF u, VF v, V3 uv_dx,
                                   V3 uv_dy, MF& far) {
  const DI di;
  const VF w = hn::Set(df, float(texture.levels[0].width));
  const VF h = hn::Set(df, float(texture.levels[0].height));
  auto length = [&](V3 g) {
    const VF x = g.x * w, y = g.y * h;
    return hn::Sqrt(x * x + y * y);
  };
  const VF lod = hn::Log2(df, hn::Max(length(uv_dx), length(uv_dy)));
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
    const V3 rgb = fetch_rgb(df, texture.levels[level], TextureFilter::kBilinear, taps);
    far = hn::Or(far, hn::And(hn::Or(is_lower, is_upper), taps.far));
    a = select(is_lower, rgb, a);
    b = select(is_upper, rgb, b);
  }
  // glm::mix(a, b, t) = a·(1 − t) + b·t; t = 0 takes a alone, as sample_trilinear does.
  const V3 mixed = a * (hn::Set(df, 1.0f) - t) + b * t;
  return select(hn::Eq(t, hn::Zero(df)), a, mixed);
}

// V of one light's shadow map at the points p with unit normals n, as ShadowMapSet::visibility
// (shadow_lookup_point, then shadow_visibility): 3×3 PCF in the point's face, the taps read by
// gathers when all nine lie in one drawn tile of the face; any other lane (a block across a
// tile or face edge) takes the scalar lookup.
HWY_INLINE VF shadow_visibility_simd(DF df, const ShadowMapView& map, V3 p, V3 n, MF active) {
  const DI di;
  // shadow_lookup_point: off the surface along n by half a texel, most where the light grazes.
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
  const V3 q = select(moved, p + n * ((hn::Set(df, kShadowNormalOffset) * texel) * sin_angle), p);

  VI face = hn::Zero(di);
  if (map.type == LightType::kPoint) {  // cube_face_of
    const V3 d = q - splat(df, map.light_position);
    const VF ax = hn::Abs(d.x), ay = hn::Abs(d.y), az = hn::Abs(d.z);
    const MF x_major = hn::And(hn::Ge(ax, ay), hn::Ge(ax, az));
    const MF y_major = hn::Ge(ay, az);
    const VI one = hn::Set(di, 1);
    auto pick = [&](VF coordinate, int positive) {
      return hn::Add(hn::Set(di, positive),
                     hn::IfThenElseZero(hn::RebindMask(di, hn::Lt(coordinate, hn::Zero(df))), one));
    };
    face = hn::IfThenElse(hn::RebindMask(di, x_major), pick(d.x, 0),
                          hn::IfThenElse(hn::RebindMask(di, y_major), pick(d.y, 2), pick(d.z, 4)));
  }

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

void ShadeFragments(const ShadingData& d, const TriangleSetup* triangles, const ShadowMapView* maps,
                    int material_index, const uint16_t* pixels, const uint32_t* ids,
                    const uint32_t* outputs, int count, int x0, int y0, glm::vec3* out) {
  const DF df;
  const DI di;
  const int lanes = int(hn::Lanes(df));
  const Material& material = d.materials[material_index];
  const float* world = &d.world[0].x;
  const float* normals = &d.normal[0].x;
  const float* uvs = &d.uv[0].x;
  const float specular_norm = (material.ns + 8.0f) / (8.0f * kPi);
  const bool has_specular = material.ks != glm::vec3(0.0f);
  const bool lod = filter_uses_lod(d.filter);
  alignas(64) float colour[3][kMaxLanes];
  alignas(64) uint16_t tail_pixels[kMaxLanes];
  const hn::Rebind<uint16_t, DI> du16;
  for (int first = 0; first < count; first += lanes) {
    // A last, partial vector repeats its last fragment.
    auto fragment = [&](int lane) { return std::min(first + lane, count - 1); };
    const uint16_t* lane_pixels = pixels + first;
    if (first + lanes > count) {
      for (int lane = 0; lane < lanes; ++lane) tail_pixels[lane] = pixels[fragment(lane)];
      lane_pixels = tail_pixels;
    }
    const VI pixel = hn::PromoteTo(di, hn::LoadU(du16, lane_pixels));
    const VF pixel_x = hn::ConvertTo(df, hn::And(pixel, hn::Set(di, kTileSize - 1)));
    const VF pixel_y = hn::ConvertTo(df, hn::ShiftRight<6>(pixel));
    static_assert(kTileSize == 64, "row of a tile pixel: >> 6");

    LaneTriangles lt;
    for (int run_first = 0; run_first < lanes;) {
      const uint32_t id = ids[fragment(run_first)];
      int run_end = run_first + 1;
      while (run_end < lanes && ids[fragment(run_end)] == id) ++run_end;
      const bool whole = run_first == 0;  // the first run sets every lane; later ones blend in
      const MF in_run =
          hn::AndNot(hn::FirstN(df, size_t(run_first)), hn::FirstN(df, size_t(run_end)));
      auto put = [&](VF& v, float value) {
        v = whole ? hn::Set(df, value) : hn::IfThenElse(in_run, hn::Set(df, value), v);
      };
      const TriangleSetup& t = triangles[id];
      const TriangleAttributes& a = d.attributes[id];
      const SourceTriangle& source = d.sources[a.source];
      const int tile_pixel = lane_pixels[run_first];
      const int x = tile_pixel % kTileSize, y = tile_pixel / kTileSize;
      // E_k at the pixel centre, exactly as the raster has it.
      const int64_t px = int64_t(x0 + x) * kSubpixelScale + kSubpixelScale / 2;
      const int64_t py = int64_t(y0 + y) * kSubpixelScale + kSubpixelScale / 2;
      put(lt.run_x, float(x));
      put(lt.run_y, float(y));
      put(lt.inv_area2, 1.0f / float(a.area2));
      for (int k = 0; k < 3; ++k) {
        put(lt.edge[k], float(int64_t(t.a[k]) * px + int64_t(t.b[k]) * py + edge_constant(t, k)));
        put(lt.edge_dx[k], float(t.a[k]) * kSubpixelScale);
        put(lt.edge_dy[k], float(t.b[k]) * kSubpixelScale);
        put(lt.inv_w[k], a.inv_w[k]);
        for (int c = 0; c < 3; ++c) put(lt.bw[k][c], a.source_bary[k][c] * a.inv_w[k]);
        const VI v = hn::Set(di, int32_t(source.v[k]));
        lt.vertex[k] = whole ? v : hn::IfThenElse(hn::RebindMask(di, in_run), v, lt.vertex[k]);
      }
      put(lt.facing, a.back_facing ? -1.0f : 1.0f);
      run_first = run_end;
    }

    // interpolate_pixel: λ_k = E_k / (2·area), clamped onto the triangle and normalised, then
    // b/w and 1/w. Each lane's E_k steps from its run's first pixel by whole pixels.
    const VF step_x = pixel_x - lt.run_x, step_y = pixel_y - lt.run_y;
    const VF inv_area2 = lt.inv_area2;
    VF l[3], sum = hn::Zero(df);
    for (int k = 0; k < 3; ++k) {
      const VF edge = lt.edge[k] + (lt.edge_dx[k] * step_x + lt.edge_dy[k] * step_y);
      l[k] = hn::Max(edge * inv_area2, hn::Zero(df));
      sum = sum + l[k];
    }
    const VF inv_sum = hn::Set(df, 1.0f) / sum;
    VF num[3] = {hn::Zero(df), hn::Zero(df), hn::Zero(df)}, den = hn::Zero(df);
    for (int k = 0; k < 3; ++k) {
      const VF lk = l[k] * inv_sum;
      for (int c = 0; c < 3; ++c) num[c] = num[c] + lk * lt.bw[k][c];
      den = den + lk * lt.inv_w[k];
    }
    const VF inv_den = hn::Set(df, 1.0f) / den;
    const VF b[3] = {num[0] * inv_den, num[1] * inv_den, num[2] * inv_den};
    // Their derivatives per pixel, by the quotient rule, for the texture LOD.
    VF db_dx[3] = {hn::Zero(df), hn::Zero(df), hn::Zero(df)},
       db_dy[3] = {db_dx[0], db_dx[1], db_dx[2]};
    if (lod) {
      VF num_dx[3] = {hn::Zero(df), hn::Zero(df), hn::Zero(df)}, den_dx = hn::Zero(df);
      VF num_dy[3] = {hn::Zero(df), hn::Zero(df), hn::Zero(df)}, den_dy = hn::Zero(df);
      for (int k = 0; k < 3; ++k) {
        const VF dl_dx = lt.edge_dx[k] * inv_area2, dl_dy = lt.edge_dy[k] * inv_area2;
        for (int c = 0; c < 3; ++c) {
          num_dx[c] = num_dx[c] + dl_dx * lt.bw[k][c];
          num_dy[c] = num_dy[c] + dl_dy * lt.bw[k][c];
        }
        den_dx = den_dx + dl_dx * lt.inv_w[k];
        den_dy = den_dy + dl_dy * lt.inv_w[k];
      }
      const VF inv_den2 = inv_den * inv_den;
      for (int c = 0; c < 3; ++c) {
        db_dx[c] = (num_dx[c] * den - num[c] * den_dx) * inv_den2;
        db_dy[c] = (num_dy[c] * den - num[c] * den_dy) * inv_den2;
      }
    }
    const VI* vertex = lt.vertex;
    const V3 position = interpolate(df, world, 3, vertex, b);
    V3 normal = interpolate(df, normals, 3, vertex, b);
    const V3 uv = interpolate(df, uvs, 2, vertex, b);
    // Level 0's taps, for nearest and bilinear filtering, asked for now and read after the lights.
    const bool single_level = material.map_kd >= 0 && !lod;
    TexelTaps taps{};
    if (single_level) {
      const TextureLevelView& level = d.textures[material.map_kd].levels[0];
      taps = texel_taps(df, level, d.filter, uv.x, uv.y);
      prefetch_taps(df, level, d.filter, taps);
    }

    // The surface frame: unit normal (towards the viewer for back faces) and unit v.
    const VF length = hn::Sqrt(dot(normal, normal));
    normal = select(hn::Gt(length, hn::Zero(df)), normal * (hn::Set(df, 1.0f) / length),
                    splat(df, glm::vec3(0.0f, 1.0f, 0.0f)));
    normal = normal * lt.facing;
    const V3 to_eye_unnormalised = splat(df, d.eye) - position;
    const VF eye_distance = hn::Sqrt(dot(to_eye_unnormalised, to_eye_unnormalised));
    const V3 to_eye = select(hn::Gt(eye_distance, hn::Zero(df)),
                             to_eye_unnormalised * (hn::Set(df, 1.0f) / eye_distance), normal);

    // shade_blinn_phong, its sum over lights split in two, Σ E·(n·l) for the diffuse term and
    // Σ E·lobe·(n·l) for the specular one, so that the shadow lookups come before the diffuse
    // map is read and the cache misses of both are in flight at once.
    V3 diffuse = splat(df, glm::vec3(0.0f)), specular = diffuse;
    for (int i = 0; i < d.light_count; ++i) {
      const Light& light = d.lights[i];
      V3 to_light, irradiance;
      MF reaches = hn::FirstN(df, size_t(lanes));
      if (light.type == LightType::kDirectional) {
        to_light = splat(df, -light.direction);
        irradiance = splat(df, light.color * light.irradiance);
      } else {
        const V3 dl = splat(df, light.position) - position;
        const VF r2 = dot(dl, dl);
        reaches = hn::Gt(r2, hn::Zero(df));
        to_light = dl * (hn::Set(df, 1.0f) / hn::Sqrt(r2));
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
        irradiance = splat(df, light.color) * e;
      }
      const VF n_dot_l = dot(normal, to_light);
      const MF lit_anything =
          hn::Or(hn::Or(hn::Ne(irradiance.x, hn::Zero(df)), hn::Ne(irradiance.y, hn::Zero(df))),
                 hn::Ne(irradiance.z, hn::Zero(df)));
      MF active = hn::And(reaches, hn::And(hn::Gt(n_dot_l, hn::Zero(df)), lit_anything));
      if (hn::AllFalse(df, active)) continue;
      if (maps) {
        const VF v = shadow_visibility_simd(df, maps[i], position, normal, active);
        active = hn::And(active, hn::Ne(v, hn::Zero(df)));
        irradiance = irradiance * v;
      }
      const V3 received = irradiance * n_dot_l;
      diffuse = select(active, diffuse + received, diffuse);
      if (has_specular) {
        const V3 h = to_light + to_eye;
        const VF h_length = hn::Sqrt(dot(h, h));
        const MF has_half = hn::Gt(h_length, hn::Zero(df));
        const VF n_dot_h = hn::Max(hn::Zero(df), dot(normal, h * (hn::Set(df, 1.0f) / h_length)));
        const V3 lobe = splat(df, material.ks * specular_norm) * power(df, n_dot_h, material.ns);
        specular = select(hn::And(active, has_half), specular + received * lobe, specular);
      }
    }

    // evaluate_material: the diffuse map, if any; ks and ke are constants (simd_shades).
    V3 albedo = splat(df, material.kd);
    if (material.map_kd >= 0) {
      const TextureView& texture = d.textures[material.map_kd];
      MF far;
      V3 uv_dx{}, uv_dy{};
      V3 rgb;
      if (lod) {
        uv_dx = interpolate(df, uvs, 2, vertex, db_dx);
        uv_dy = interpolate(df, uvs, 2, vertex, db_dy);
        rgb = sample_trilinear_rgb(df, texture, uv.x, uv.y, uv_dx, uv_dy, far);
      } else {
        rgb = fetch_rgb(df, texture.levels[0], d.filter, taps);
        far = taps.far;
      }
      if (!hn::AllFalse(df, far)) {
        alignas(64) float u[kMaxLanes], v[kMaxLanes], r[kMaxLanes], g[kMaxLanes], bl[kMaxLanes];
        alignas(64) float dudx[kMaxLanes], dvdx[kMaxLanes], dudy[kMaxLanes], dvdy[kMaxLanes];
        alignas(64) int32_t take[kMaxLanes];
        hn::Store(uv.x, df, u);
        hn::Store(uv.y, df, v);
        hn::Store(uv_dx.x, df, dudx);
        hn::Store(uv_dx.y, df, dvdx);
        hn::Store(uv_dy.x, df, dudy);
        hn::Store(uv_dy.y, df, dvdy);
        hn::Store(rgb.x, df, r);
        hn::Store(rgb.y, df, g);
        hn::Store(rgb.z, df, bl);
        hn::Store(hn::VecFromMask(di, hn::RebindMask(di, far)), di, take);
        for (int lane = 0; lane < lanes; ++lane) {
          if (!take[lane]) continue;
          const UvGradient gradient{{dudx[lane], dvdx[lane]}, {dudy[lane], dvdy[lane]}};
          const glm::vec4 texel =
              sample_texture(texture, glm::vec2(u[lane], v[lane]), gradient, d.filter, 1);
          r[lane] = texel.r;
          g[lane] = texel.g;
          bl[lane] = texel.b;
        }
        rgb = {hn::Load(df, r), hn::Load(df, g), hn::Load(df, bl)};
      }
      albedo = albedo * rgb;
    }

    const V3 radiance = (splat(df, material.ke) + splat(df, d.ambient) * albedo) +
                        (albedo * hn::Set(df, 1.0f / kPi)) * diffuse + specular;
    hn::Store(radiance.x, df, colour[0]);
    hn::Store(radiance.y, df, colour[1]);
    hn::Store(radiance.z, df, colour[2]);
    for (int lane = 0; lane < lanes && first + lane < count; ++lane)
      out[outputs[first + lane]] = glm::vec3(colour[0][lane], colour[1][lane], colour[2][lane]);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace facet {

HWY_EXPORT(ShadeFragments);

bool simd_shades(const ShadingData& d, const Material& material) {
  // Lanes gather vertex attributes by 32-bit index (vertex · 3 + component).
  if (d.vertex_count >= (size_t(1) << 29)) return false;
  if (material.map_normal >= 0 || material.map_ks >= 0 || material.map_ke >= 0) return false;
  if (d.filter == TextureFilter::kAnisotropic) return false;
  if (material.map_kd < 0) return true;
  const TextureLevelView& level = d.textures[material.map_kd].levels[0];
  return int64_t(level.width) * level.height * 4 < (int64_t(1) << 31);
}

void shade_fragments_simd(const ShadingData& d, const TriangleSetup* triangles,
                          const ShadowMapView* maps, int material, const uint16_t* pixels,
                          const uint32_t* ids, const uint32_t* outputs, int count, int x0, int y0,
                          glm::vec3* out) {
  HWY_DYNAMIC_DISPATCH(ShadeFragments)
  (d, triangles, maps, material, pixels, ids, outputs, count, x0, y0, out);
}

}  // namespace facet
#endif  // HWY_ONCE
