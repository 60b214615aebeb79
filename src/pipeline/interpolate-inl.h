// The lane-wise sibling of interpolate.h for the shade stage's SIMD path: the perspective-correct
// barycentrics of a vector of fragments (a pixel centre and the triangle it is shaded for, each)
// and the vertex attributes they interpolate, as interpolate_pixel and interpolate_vertex compute
// them, in float where the scalar pixel interpolates in double (tests/pipeline/test_lanes.cpp
// holds them to it, within 1e-4, on every target).
// Included once per target (Highway's per-target include guard, as core/lanes-inl.h).
#if defined(FACET_PIPELINE_INTERPOLATE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FACET_PIPELINE_INTERPOLATE_INL_H_
#undef FACET_PIPELINE_INTERPOLATE_INL_H_
#else
#define FACET_PIPELINE_INTERPOLATE_INL_H_
#endif

#include <hwy/highway.h>

#include "core/lanes-inl.h"
#include "pipeline/interpolate.h"
#include "pipeline/shade_pixel.h"

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {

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

// interpolate_vertex per lane: b0·a[v0] + b1·a[v1] + b2·a[v2] for a vec3 (or, with
// `components` 2, vec2) attribute of floats, gathering the three vertices' components.
HWY_INLINE V3 interpolate_vertex(DF df, const float* attribute, int components, const VI* vertex,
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

// The LaneTriangles of a vector of fragments of the tile whose first pixel is (x0, y0): lane k
// is tile pixel lane_pixels[k] (y · kTileSize + x) seeing triangle lane_ids[k].
HWY_INLINE LaneTriangles lane_triangles(DF df, const ShadingData& d, const TriangleSetup* triangles,
                                        const uint32_t* lane_ids, const uint16_t* lane_pixels,
                                        int x0, int y0) {
  const DI di;
  const int lanes = int(hn::Lanes(df));
  LaneTriangles lt;
  for (int run_first = 0; run_first < lanes;) {
    const uint32_t id = lane_ids[run_first];
    int run_end = run_first + 1;
    while (run_end < lanes && lane_ids[run_end] == id) ++run_end;
    const bool whole = run_first == 0;  // the first run sets every lane; later ones blend in
    const MF in_run =
        hn::AndNot(hn::FirstN(df, size_t(run_first)), hn::FirstN(df, size_t(run_end)));
    auto put = [&](VF& v, float value) {
      v = whole ? hn::Set(df, value) : hn::IfThenElse(in_run, hn::Set(df, value), v);
    };
    const TriangleSetup& t = triangles[id];
    const TriangleAttributes& a = d.attributes[id];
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
      const VI v = hn::Set(di, int32_t(a.vertex[k]));
      lt.vertex[k] = whole ? v : hn::IfThenElse(hn::RebindMask(di, in_run), v, lt.vertex[k]);
    }
    put(lt.facing, a.back_facing ? -1.0f : 1.0f);
    run_first = run_end;
  }
  return lt;
}

// interpolate_pixel per lane: λ_k = E_k / (2·area), clamped onto the triangle and normalised,
// then b/w and 1/w, and (with `derivatives`) their derivatives per pixel step. The lanes' pixels
// are (pixel_x, pixel_y) in the tile; each lane's E_k steps from its run's first pixel by whole
// pixels.
struct LanePixelBarycentrics {
  VF b[3], db_dx[3], db_dy[3];
};
HWY_INLINE LanePixelBarycentrics interpolate_pixel(DF df, const LaneTriangles& lt, VF pixel_x,
                                                   VF pixel_y, bool derivatives) {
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
  LanePixelBarycentrics out;
  for (int c = 0; c < 3; ++c) out.b[c] = num[c] * inv_den;
  for (int c = 0; c < 3; ++c) out.db_dx[c] = out.db_dy[c] = hn::Zero(df);
  if (!derivatives) return out;
  // Quotient rule: d(n/d) = (n'·d - n·d') / d².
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
    out.db_dx[c] = (num_dx[c] * den - num[c] * den_dx) * inv_den2;
    out.db_dy[c] = (num_dy[c] * den - num[c] * den_dy) * inv_den2;
  }
  return out;
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#endif  // FACET_PIPELINE_INTERPOLATE_INL_H_
