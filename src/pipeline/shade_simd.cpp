// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/shade_simd.cpp"
#include "pipeline/shade_simd.h"

#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include <algorithm>

// The lane-wise siblings of the scalar headers shade_triangle_at is written with.
#include "core/lanes-inl.h"
#include "pipeline/interpolate-inl.h"
#include "shading/lighting-inl.h"
#include "shading/sampling-inl.h"
#include "shading/shadow_map-inl.h"

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {

// The albedo's texture factor: map_Kd at uv (its derivatives with a LOD), lane-wise, and by the
// scalar sample_texture for the lanes the vectors cannot reach (texel coordinates ≥ 2^23).
HWY_INLINE V3 sample_diffuse_map(DF df, const ShadingData& d, const TextureView& texture, V3 uv,
                                 V3 uv_dx, V3 uv_dy, bool lod, const TexelTaps& taps) {
  const DI di;
  MF far;
  V3 rgb;
  if (lod) {
    rgb = sample_trilinear(df, texture, uv.x, uv.y, texture_lod(df, texture, uv_dx, uv_dy), far);
  } else {
    rgb = sample_taps(df, texture.levels[0], d.filter, taps);
    far = taps.far;
  }
  if (hn::AllFalse(df, far)) return rgb;
  alignas(64) float u[kMaxLanes], v[kMaxLanes], r[kMaxLanes], g[kMaxLanes], b[kMaxLanes];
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
  hn::Store(rgb.z, df, b);
  hn::Store(hn::VecFromMask(di, hn::RebindMask(di, far)), di, take);
  for (size_t lane = 0; lane < hn::Lanes(df); ++lane) {
    if (!take[lane]) continue;
    const UvGradient gradient{{dudx[lane], dvdx[lane]}, {dudy[lane], dvdy[lane]}};
    const glm::vec4 texel =
        sample_texture(texture, glm::vec2(u[lane], v[lane]), gradient, d.filter, 1);
    r[lane] = texel.r;
    g[lane] = texel.g;
    b[lane] = texel.b;
  }
  return {hn::Load(df, r), hn::Load(df, g), hn::Load(df, b)};
}

// The vertex attributes that the fragments [first, end) will gather, asked for a vector ahead:
// their vertices are scattered over arrays of megabytes, so each gather would otherwise wait on
// memory. Runs of one triangle are asked once.
HWY_INLINE void prefetch_vertices(const ShadingData& d, const uint32_t* ids, int first, int end) {
  uint32_t previous = kNoTriangle;
  for (int f = first; f < end; ++f) {
    if (ids[f] == previous) continue;
    previous = ids[f];
    for (uint32_t v : d.attributes[ids[f]].vertex) {
      __builtin_prefetch(&d.world[v]);
      __builtin_prefetch(&d.normal[v]);
      __builtin_prefetch(&d.uv[v]);
    }
  }
}

// shade_triangle_at (shade_pixel.h), a vector of fragments at a time.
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
  const bool lod = filter_uses_lod(d.filter);
  auto visibility = [&](int light, V3 p, V3 n, MF active) {
    if (!maps) return hn::Set(df, 1.0f);
    return shadow_visibility(df, maps[light], shadow_lookup_point(df, maps[light], p, n, active),
                             active);
  };
  alignas(64) float colour[3][kMaxLanes];
  alignas(64) uint16_t tail_pixels[kMaxLanes];
  alignas(64) uint32_t tail_ids[kMaxLanes];
  const hn::Rebind<uint16_t, DI> du16;
  prefetch_vertices(d, ids, 0, std::min(count, lanes));
  for (int first = 0; first < count; first += lanes) {
    prefetch_vertices(d, ids, std::min(count, first + lanes), std::min(count, first + 2 * lanes));
    // A last, partial vector repeats its last fragment.
    const uint16_t* lane_pixels = pixels + first;
    const uint32_t* lane_ids = ids + first;
    if (first + lanes > count) {
      for (int lane = 0; lane < lanes; ++lane) {
        tail_pixels[lane] = pixels[std::min(first + lane, count - 1)];
        tail_ids[lane] = ids[std::min(first + lane, count - 1)];
      }
      lane_pixels = tail_pixels;
      lane_ids = tail_ids;
    }
    const VI pixel = hn::PromoteTo(di, hn::LoadU(du16, lane_pixels));
    const VF pixel_x = hn::ConvertTo(df, hn::And(pixel, hn::Set(di, kTileSize - 1)));
    const VF pixel_y = hn::ConvertTo(df, hn::ShiftRight<6>(pixel));
    static_assert(kTileSize == 64, "row of a tile pixel: >> 6");

    const LaneTriangles lt = lane_triangles(df, d, triangles, lane_ids, lane_pixels, x0, y0);
    const LanePixelBarycentrics pb = interpolate_pixel(df, lt, pixel_x, pixel_y, lod);
    const V3 position = interpolate_vertex(df, world, 3, lt.vertex, pb.b);
    V3 normal = interpolate_vertex(df, normals, 3, lt.vertex, pb.b);
    const V3 uv = interpolate_vertex(df, uvs, 2, lt.vertex, pb.b);
    // Level 0's taps, for nearest and bilinear filtering, asked for now and read after the lights.
    TexelTaps taps{};
    if (material.map_kd >= 0 && !lod) {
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
    // The shadow lookups come before the diffuse map is read, so that the cache misses of both
    // are in flight at once.
    const BlinnPhongSums sums = blinn_phong_sums(df, position, normal, to_eye, material.ks,
                                                 material.ns, d.lights, d.light_count, visibility);

    // evaluate_material: the diffuse map, if any; ks and ke are constants (simd_shades).
    V3 albedo = splat(df, material.kd);
    if (material.map_kd >= 0) {
      const V3 uv_dx = lod ? interpolate_vertex(df, uvs, 2, lt.vertex, pb.db_dx) : V3{};
      const V3 uv_dy = lod ? interpolate_vertex(df, uvs, 2, lt.vertex, pb.db_dy) : V3{};
      albedo = albedo *
               sample_diffuse_map(df, d, d.textures[material.map_kd], uv, uv_dx, uv_dy, lod, taps);
    }
    if (d.color) albedo = albedo * interpolate_vertex(df, &d.color[0].x, 3, lt.vertex, pb.b);

    const V3 radiance = blinn_phong_radiance(df, material.ke, d.ambient, albedo, sums);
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
