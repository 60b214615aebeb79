// The setup of one triangle (SPEC §4), shared by the CPU setup stage (setup.cpp) and the CUDA
// backend (core/hd.h): rejects it when wholly outside one frustum plane, clips the rest against
// near and far (and against the guard band where a vertex lies beyond it) in homogeneous space,
// divides, snaps to the 1/256-pixel grid, culls by the sign of the snapped area and orients the
// survivors so that their inside is positive. Everything that feeds snapping is deterministic
// float maths (-ffp-contract=off here, --fmad=false under nvcc), so a vertex shared by two
// triangles snaps to one grid point on either side.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "core/hd.h"
#include "facet/facet.h"
#include "pipeline/frame_data.h"

namespace facet {

// What setup needs of the view: the sample grid, the cull mode and the depth bias.
struct SetupParams {
  int width = 0, height = 0;
  CullMode cull = CullMode::kBack;
  float depth_bias_constant = 0.0f;
  float depth_bias_slope = 0.0f;
};

namespace setup_detail {

struct ClipPoint {
  glm::vec4 clip;
  glm::vec3 bary;  // where the point lies in its source triangle
};

constexpr int kMaxPolygon = 16;  // 3 vertices + at most one more per clipping plane (6)

// Sutherland–Hodgman against the half-space dot(plane, clip) ≥ 0. The intersection point is
// computed from the inside endpoint towards the outside one, so the two triangles sharing a
// clipped edge compute the same point bit for bit.
FACET_HD inline int clip_polygon(const ClipPoint* in, int count, glm::vec4 plane, ClipPoint* out) {
  int written = 0;
  for (int i = 0; i < count; ++i) {
    const ClipPoint& p = in[i];
    const ClipPoint& q = in[(i + 1) % count];
    float dp = glm::dot(plane, p.clip), dq = glm::dot(plane, q.clip);
    if (dp >= 0.0f) out[written++] = p;
    if ((dp >= 0.0f) != (dq >= 0.0f)) {
      const ClipPoint& inside = dp >= 0.0f ? p : q;
      const ClipPoint& outside = dp >= 0.0f ? q : p;
      float d_in = dp >= 0.0f ? dp : dq, d_out = dp >= 0.0f ? dq : dp;
      float t = d_in / (d_in - d_out);
      out[written].clip = inside.clip + t * (outside.clip - inside.clip);
      out[written].bary = inside.bary + t * (outside.bary - inside.bary);
      ++written;
    }
  }
  return written;
}

// llround(v · 256) without the library call: v · 256 is exact in double (a float has 24 bits),
// and so is adding ±0.5 below 2^52, so truncating gives round-half-away-from-zero exactly. The
// conversion to int64 itself truncates (one cvttsd2si; x86-64's baseline has no roundsd for
// std::trunc). Only |v| < 2^22 reaches here (checked by the caller before the result is used).
FACET_HD inline int64_t round_to_subpixel(float v) {
  const double scaled = double(v) * kSubpixelScale;
  const double biased = scaled + (scaled >= 0.0 ? 0.5 : -0.5);
  return std::abs(biased) < 9.0e18 ? int64_t(biased) : 0;  // NaN, ±inf: dropped by the caller
}

FACET_HD inline int64_t floor_div(int64_t value, int64_t divisor) {
  int64_t q = value / divisor;
  return (value % divisor != 0 && (value < 0) != (divisor < 0)) ? q - 1 : q;
}

struct ScreenVertex {
  int64_t x, y;  // snapped, subpixel units, y down
  float z;       // window depth
  float inv_w;
  glm::vec3 bary;
};

// Builds the TriangleSetup and TriangleAttributes of one snapped, non-degenerate, already oriented
// (area2 > 0) piece. Returns false when it covers no pixel of the image.
FACET_HD inline bool build_setup(const ScreenVertex v[3], int64_t area2, const SetupParams& view,
                                 const SourceTriangle& triangle, uint32_t source, bool back_facing,
                                 TriangleSetup& out, TriangleAttributes& attributes) {
  int64_t min_x = std::min(v[0].x, std::min(v[1].x, v[2].x));
  int64_t max_x = std::max(v[0].x, std::max(v[1].x, v[2].x));
  int64_t min_y = std::min(v[0].y, std::min(v[1].y, v[2].y));
  int64_t max_y = std::max(v[0].y, std::max(v[1].y, v[2].y));
  // Every sample lies strictly inside its pixel, so the pixels whose area meets the box are
  // the only candidates.
  out.min_x = int(std::max<int64_t>(0, floor_div(min_x, kSubpixelScale)));
  out.min_y = int(std::max<int64_t>(0, floor_div(min_y, kSubpixelScale)));
  out.max_x = int(std::min<int64_t>(view.width - 1, floor_div(max_x, kSubpixelScale)));
  out.max_y = int(std::min<int64_t>(view.height - 1, floor_div(max_y, kSubpixelScale)));
  if (out.min_x > out.max_x || out.min_y > out.max_y) return false;

  out.flags = triangle.alpha_tested ? kAlphaTested : 0;
  int64_t exact_c[3];
  for (int k = 0; k < 3; ++k) {
    const ScreenVertex& from = v[(k + 1) % 3];
    const ScreenVertex& to = v[(k + 2) % 3];
    int64_t dx = to.x - from.x, dy = to.y - from.y;
    out.a[k] = int32_t(-dy);
    out.b[k] = int32_t(dx);
    exact_c[k] = dy * from.x - dx * from.y;
    // D3D10 top-left rule, image space with y down and the inside on the positive side: a left
    // edge runs upwards (dy < 0), a top edge is horizontal and runs rightwards. Samples exactly
    // on any other edge are out: E ≥ 1 there, i.e. E - 1 ≥ 0.
    bool top_left = dy < 0 || (dy == 0 && dx > 0);
    out.c[k] = top_left ? exact_c[k] : exact_c[k] - 1;
    if (!top_left) out.flags |= kNotTopLeft << k;
  }

  const int64_t x_ref = depth_reference_x(out), y_ref = depth_reference_y(out);
  double z_ref = 0, dz_dx = 0, dz_dy = 0;
  for (int k = 0; k < 3; ++k) {
    double e = double(int64_t(out.a[k]) * x_ref + int64_t(out.b[k]) * y_ref + exact_c[k]);
    z_ref += e * v[k].z;
    dz_dx += double(out.a[k]) * v[k].z;
    dz_dy += double(out.b[k]) * v[k].z;
  }
  out.dz_dx = float(dz_dx / double(area2));
  out.dz_dy = float(dz_dy / double(area2));
  double max_slope = std::max(std::abs(dz_dx), std::abs(dz_dy)) / double(area2) * kSubpixelScale;
  out.z_ref =
      float(z_ref / double(area2) + view.depth_bias_constant + view.depth_bias_slope * max_slope);
  attributes.area2 = area2;
  for (int k = 0; k < 3; ++k) {
    attributes.inv_w[k] = v[k].inv_w;
    attributes.source_bary[k] = v[k].bary;
  }
  attributes.source = source;
  attributes.material = triangle.material;
  for (int k = 0; k < 3; ++k) attributes.vertex[k] = triangle.v[k];
  attributes.back_facing = back_facing;
  return true;
}

}  // namespace setup_detail

// Each of the six planes clipped against adds at most one vertex: at most 9 vertices, 7 pieces.
constexpr int kMaxPieces = 7;

namespace setup_detail {

// The clip planes as glm::dot(plane, clip) ≥ 0: the frustum, then the guard band, x_ndc within
// ±(1 + 2G/W), which keeps x within G pixels of the image.
struct ClipPlanes {
  glm::vec4 frustum[6], guard[4];
  FACET_HD explicit ClipPlanes(const SetupParams& view) {
    const float gx = 1.0f + 2.0f * kGuardBandPixels / float(view.width);
    const float gy = 1.0f + 2.0f * kGuardBandPixels / float(view.height);
    const glm::vec4 f[6] = {{1, 0, 0, 1},  {-1, 0, 0, 1}, {0, 1, 0, 1},
                            {0, -1, 0, 1}, {0, 0, 1, 1},  {0, 0, -1, 1}};
    const glm::vec4 g[4] = {{-1, 0, 0, gx}, {1, 0, 0, gx}, {0, -1, 0, gy}, {0, 1, 0, gy}};
    for (int p = 0; p < 6; ++p) frustum[p] = f[p];
    for (int p = 0; p < 4; ++p) guard[p] = g[p];
  }
};

// A clip-space point divided and snapped: clipping keeps every point within the guard band,
// less than 2^21 pixels from the image (kGuardBandPixels); only float overflow on the way there
// (clip coordinates near FLT_MAX, whose plane distances overflow to inf, making t NaN) breaks
// that, and such a piece would overflow the 64-bit edge functions, so it is dropped
// (`representable` false), not snapped.
FACET_HD inline ScreenVertex to_screen(const glm::vec4& c, glm::vec3 bary, float width,
                                       float height, bool& representable) {
  ScreenVertex s;
  const float inv_w = 1.0f / c.w;
  const float x = (c.x * inv_w * 0.5f + 0.5f) * width;
  const float y = (0.5f - c.y * inv_w * 0.5f) * height;  // image y runs down
  representable =
      std::abs(x) < 2.0f * kGuardBandPixels && std::abs(y) < 2.0f * kGuardBandPixels && c.w > 0.0f;
  s.x = round_to_subpixel(x);
  s.y = round_to_subpixel(y);
  s.z = c.z * inv_w * 0.5f + 0.5f;
  s.inv_w = inv_w;
  s.bary = bary;
  return s;
}

}  // namespace setup_detail

// What setup needs of one vertex on its own: the planes it lies outside of, and where it snaps
// when its triangle needs no clipping. Found once per vertex by the CPU's setup stage (a vertex
// is shared by about six triangles), per corner by setup_triangle.
constexpr uint32_t kOutsideFrustum = 0x3f;       // bit p: outside frustum plane p
constexpr uint32_t kOutsideClipped = 0x3f0;      // near, far and the four guard-band planes
constexpr uint32_t kNotFinite = 1u << 10;        // a NaN or infinite coordinate
constexpr uint32_t kUnrepresentable = 1u << 11;  // its snap is not to be used (to_screen)
struct SnappedVertex {
  int64_t x, y;  // snapped, subpixel units, y down
  float z, inv_w;
  uint32_t outside;
};

// The SnappedVertex of clip-space point c, with the planes of `view`.
FACET_HD inline SnappedVertex snap_vertex(const glm::vec4& c,
                                          const setup_detail::ClipPlanes& planes,
                                          const SetupParams& view) {
  using namespace setup_detail;
  SnappedVertex v;
  // glm::dot(plane, c) < 0 for each plane, written out: glm sums (p.x·x + p.y·y) + (p.z·z +
  // p.w·w), and a plane has one ±1 and one w coefficient, so for finite c its zero products add
  // nothing and the dot product is the one sum below, bit for bit (up to the sign of a zero,
  // which `< 0` does not see). A non-finite c is culled whatever the bits say.
  const float gx_w = planes.guard[0].w * c.w, gy_w = planes.guard[2].w * c.w;
  v.outside = unsigned(c.x + c.w < 0.0f) | unsigned(c.w - c.x < 0.0f) << 1 |
              unsigned(c.y + c.w < 0.0f) << 2 | unsigned(c.w - c.y < 0.0f) << 3 |
              unsigned(c.z + c.w < 0.0f) << 4 | unsigned(c.w - c.z < 0.0f) << 5 |
              unsigned(gx_w - c.x < 0.0f) << 6 | unsigned(c.x + gx_w < 0.0f) << 7 |
              unsigned(gy_w - c.y < 0.0f) << 8 | unsigned(c.y + gy_w < 0.0f) << 9;
  if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w)))
    v.outside |= kNotFinite;
  bool representable;
  const ScreenVertex s =
      to_screen(c, glm::vec3(0.0f), float(view.width), float(view.height), representable);
  if (!representable) v.outside |= kUnrepresentable;
  v.x = s.x;
  v.y = s.y;
  v.z = s.z;
  v.inv_w = s.inv_w;
  return v;
}

// Sets up `triangle`, source triangle `source`, with clip-space corners `clip`, snapped by
// snap_vertex into `corner`: writes its pieces to out[0..n) and out_attributes[0..n) and returns n
// (0..kMaxPieces); `survived` tells whether it passed culling (a piece may still cover no pixel
// of the image).
FACET_HD inline int setup_snapped_triangle(const glm::vec4 clip[3], const SnappedVertex corner[3],
                                           const SourceTriangle& triangle, uint32_t source,
                                           const SetupParams& view, TriangleSetup* out,
                                           TriangleAttributes* out_attributes, bool& survived) {
  using namespace setup_detail;
  survived = false;
  const uint32_t any = corner[0].outside | corner[1].outside | corner[2].outside;
  const uint32_t all = corner[0].outside & corner[1].outside & corner[2].outside;
  // Wholly outside one frustum plane, or with a vertex that has no place on the screen.
  if ((all & kOutsideFrustum) != 0 || (any & kNotFinite) != 0) return 0;

  // One triangle of the fan: culled by its snapped area's sign, oriented, set up.
  int pieces = 0;
  auto emit = [&](ScreenVertex v[3]) {
    int64_t area2 = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
    if (area2 == 0) return;  // degenerate: covers nothing
    // Counter-clockwise in NDC (y up) is a negative area with y down; mirroring flips it.
    const bool front = (area2 < 0) != triangle.mirrored;
    if ((view.cull == CullMode::kBack && !front) || (view.cull == CullMode::kFront && front))
      return;
    if (area2 < 0) {
      const ScreenVertex swap = v[1];
      v[1] = v[2];
      v[2] = swap;
      area2 = -area2;
    }
    survived = true;
    if (build_setup(v, area2, view, triangle, source, !front, out[pieces], out_attributes[pieces]))
      ++pieces;
  };
  if ((any & kOutsideClipped) == 0) {
    // Inside near, far and the guard band: the corners as snapped, the one triangle.
    if (any & kUnrepresentable) return 0;
    ScreenVertex v[3];
    for (int k = 0; k < 3; ++k)
      v[k] = {corner[k].x, corner[k].y, corner[k].z, corner[k].inv_w,
              glm::vec3(k == 0, k == 1, k == 2)};
    emit(v);
    return pieces;
  }
  const ClipPlanes planes(view);
  ClipPoint polygon[kMaxPolygon], scratch[kMaxPolygon];
  int count = 3;
  for (int k = 0; k < 3; ++k) {
    polygon[k].clip = clip[k];
    polygon[k].bary = glm::vec3(k == 0, k == 1, k == 2);
  }
  auto clip_against = [&](glm::vec4 plane) {
    bool needed = false;
    for (int k = 0; k < count; ++k) needed = needed || glm::dot(plane, polygon[k].clip) < 0.0f;
    if (!needed) return;
    count = clip_polygon(polygon, count, plane, scratch);
    for (int k = 0; k < count; ++k) polygon[k] = scratch[k];
  };
  clip_against(planes.frustum[4]);  // near: z ≥ -w, which also makes w ≥ near > 0
  clip_against(planes.frustum[5]);  // far
  for (const glm::vec4& plane : planes.guard) clip_against(plane);
  if (count < 3) return 0;
  ScreenVertex screen[kMaxPolygon];
  bool representable = true;
  for (int k = 0; k < count; ++k) {
    bool point_representable;
    screen[k] = to_screen(polygon[k].clip, polygon[k].bary, float(view.width), float(view.height),
                          point_representable);
    representable = representable && point_representable;
  }
  if (!representable) return 0;
  for (int k = 1; k + 1 < count; ++k) {
    ScreenVertex v[3] = {screen[0], screen[k], screen[k + 1]};
    emit(v);
  }
  return pieces;
}

// setup_snapped_triangle with the corners snapped here (the CUDA backend's setup).
FACET_HD inline int setup_triangle(const glm::vec4 clip[3], const SourceTriangle& triangle,
                                   uint32_t source, const SetupParams& view, TriangleSetup* out,
                                   TriangleAttributes* out_attributes, bool& survived) {
  const setup_detail::ClipPlanes planes(view);
  const SnappedVertex corner[3] = {snap_vertex(clip[0], planes, view),
                                   snap_vertex(clip[1], planes, view),
                                   snap_vertex(clip[2], planes, view)};
  return setup_snapped_triangle(clip, corner, triangle, source, view, out, out_attributes,
                                survived);
}

}  // namespace facet
