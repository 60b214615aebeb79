// Shadow maps (SPEC §5, `shadows: map`): per light, one or six depth images drawn from the
// light by the pipeline's own stages (pipeline/shadow.cpp), and the 3×3 percentage-closer
// lookup that turns them into the visibility V_i of a shaded point. Point lights use a cube of
// six 90° faces whose PCF taps continue onto the neighbouring face; spot lights one perspective
// face; directional lights one orthographic face fitted to the scene bounds.
// The lookup (shadow_visibility, shadow_lookup_point) is shared with the CUDA backend
// (core/hd.h): it reads a ShadowMapView, plain pointers to the faces' depths.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "core/hd.h"
#include "scene/scene.h"

namespace facet {

struct ShadowFace {
  glm::mat4 view_projection{1.0f};
  glm::vec3 forward{0.0f}, right{0.0f}, up{0.0f};  // cube faces: the face's axes, for taps
  // size × size window depths, 1 = nothing, stored tile after tile (row-major tiles of
  // kShadowTile × kShadowTile texels, rows top first): a 3×3 PCF tap then reads three rows
  // 256 bytes apart, not a whole map row apart — a few cache lines of one page.
  std::vector<float> depth;
  // One flag per kShadowTile × kShadowTile tile: whether anything was drawn there. Tiles no
  // triangle touches are neither cleared nor drawn, and read as "nothing" (depth 1).
  std::vector<uint8_t> tile_drawn;
  // Where each tile's texels start in `depth`: its own for a drawn tile, else the extra tile
  // after the last, which holds depth 1, so that a lookup reads any tile without asking first
  // whether it was drawn (the SIMD shading's gathers).
  std::vector<int32_t> tile_offset;
  int tiles_x = 0;
};
constexpr int kShadowTile = 64;  // = the raster's tile size (pipeline/frame_data.h kTileSize)

struct ShadowMap {
  LightType type = LightType::kPoint;
  int size = 0;
  glm::vec3 light_position{0.0f};
  // The world size of one texel: for a directional light's orthographic map, in metres; for
  // perspective maps, per metre of distance from the light.
  float texel_size = 0.0f;
  std::vector<ShadowFace> faces;  // 6 for a point light (+X −X +Y −Y +Z −Z), else 1
};

// A ShadowMap as the lookup reads it; valid while the map's faces are not redrawn or resized.
struct ShadowFaceView {
  glm::mat4 view_projection{1.0f};
  glm::vec3 forward{0.0f}, right{0.0f}, up{0.0f};
  const float* depth = nullptr;
  const uint8_t* tile_drawn = nullptr;
  int tiles_x = 0;
  const int32_t* tile_offset = nullptr;  // ShadowFace::tile_offset, or null (CUDA's maps)
};
struct ShadowMapView {
  LightType type = LightType::kPoint;
  int size = 0;
  glm::vec3 light_position{0.0f};
  float texel_size = 0.0f;
  int face_count = 0;
  ShadowFaceView faces[6];
};
ShadowMapView shadow_map_view(const ShadowMap& map);

// A frame's shadow passes: the map of each of `lights` (the frame's) planned (plan_shadow_map)
// over the scene's world bounds, into `maps`, one per light, whose faces keep their storage.
void plan_shadow_maps(const SceneData& scene, const std::vector<Light>& lights, int size,
                      std::vector<ShadowMap>& maps);
// `map` takes the planned map's light and faces (matrices and axes), and keeps its own depth
// storage, which a backend draws into.
void adopt_shadow_plan(const ShadowMap& planned, ShadowMap& map);

// The faces (matrices, no depth yet) of one light's map, fitted to the scene's world bounds.
ShadowMap plan_shadow_map(const Light& light, int size, glm::vec3 bounds_min, glm::vec3 bounds_max);
// The same into `map`, whose faces keep their depth storage (steady-state frames allocate nothing).
void plan_shadow_map(const Light& light, int size, glm::vec3 bounds_min, glm::vec3 bounds_max,
                     ShadowMap& map);

// Slope-scaled bias the shadow passes rasterize with: constant + slope · max depth slope per
// texel, in window depth. Two texels of slope keep a lit surface from shadowing itself at
// grazing light; the constant covers the rounding of depth itself.
constexpr float kShadowBiasSlope = 2.0f;
constexpr float kShadowBiasConstantPerspective = 2e-5f;
constexpr float kShadowBiasConstantOrthographic = 2e-4f;

namespace shadow_detail {

// Depth of p in a face and its texel position (x right, y down, in texels); false when p is
// outside the face's frustum depth range, or so far off the map (or NaN: a broken coordinate)
// that its texel would not fit an int — a point off the map is lit either way. x and y are
// always set, to 0 when false.
FACET_HD inline bool project(const ShadowFaceView& face, int size, glm::vec3 p, float& x, float& y,
                             float& depth) {
  x = y = 0.0f;
  depth = 1.0f;
  glm::vec4 c = face.view_projection * glm::vec4(p, 1.0f);
  if (!(c.w > 0.0f)) return false;
  float inv_w = 1.0f / c.w;
  const float px = (c.x * inv_w * 0.5f + 0.5f) * float(size);
  const float py = (0.5f - c.y * inv_w * 0.5f) * float(size);
  constexpr float kFarOff = 1 << 30;  // texels; the map has at most 16384 on a side
  if (!(std::abs(px) < kFarOff && std::abs(py) < kFarOff)) return false;
  x = px;
  y = py;
  depth = c.z * inv_w * 0.5f + 0.5f;
  return depth <= 1.0f;
}

// Where texel (i, j) of a face is stored (ShadowFace::depth).
FACET_HD inline size_t texel_index(const ShadowFaceView& face, int i, int j) {
  const size_t tile = size_t(j / kShadowTile) * face.tiles_x + i / kShadowTile;
  return tile * (kShadowTile * kShadowTile) + size_t(j % kShadowTile) * kShadowTile +
         i % kShadowTile;
}

// 1 when the texel (i, j) of the face holds nothing nearer than `depth`; taps off the map see
// no occluder.
FACET_HD inline float lit(const ShadowFaceView& face, int size, int i, int j, float depth) {
  if (i < 0 || j < 0 || i >= size || j >= size) return 1.0f;
  if (!face.tile_drawn[size_t(j / kShadowTile) * face.tiles_x + i / kShadowTile]) return 1.0f;
  return face.depth[texel_index(face, i, j)] >= depth ? 1.0f : 0.0f;
}

// The number of lit taps among the 3×3 around texel (ci, cj), all nine on the map. Most such
// blocks lie inside one tile, whose drawn flag is then read once, and the taps are three rows
// of three adjacent texels; the result is lit()'s.
FACET_HD inline float lit_3x3_inside(const ShadowFaceView& face, int size, int ci, int cj,
                                     float depth) {
  const int tx = (ci - 1) / kShadowTile, ty = (cj - 1) / kShadowTile;
  if (tx != (ci + 1) / kShadowTile || ty != (cj + 1) / kShadowTile) {
    float sum = 0.0f;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) sum += lit(face, size, ci + di, cj + dj, depth);
    return sum;
  }
  if (!face.tile_drawn[size_t(ty) * face.tiles_x + tx]) return 9.0f;
  const float* row = face.depth + texel_index(face, ci - 1, cj - 1);
  int count = 0;
  for (int dj = 0; dj < 3; ++dj, row += kShadowTile)
    count += int(row[0] >= depth) + int(row[1] >= depth) + int(row[2] >= depth);
  return float(count);
}

FACET_HD inline int cube_face_of(glm::vec3 d) {
  glm::vec3 a = glm::abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0f ? 0 : 1;
  if (a.y >= a.z) return d.y >= 0.0f ? 2 : 3;
  return d.z >= 0.0f ? 4 : 5;
}

}  // namespace shadow_detail

// Visibility in [0, 1] of world point p: the fraction of 3×3 taps around its texel whose stored
// depth is not nearer the light than p.
FACET_HD inline float shadow_visibility(const ShadowMapView& map, glm::vec3 p) {
  using namespace shadow_detail;
  const int size = map.size;
  if (map.type != LightType::kPoint) {
    float x, y, depth;
    if (!project(map.faces[0], size, p, x, y, depth)) return 1.0f;
    int i = floor_to_int(x), j = floor_to_int(y);
    if (i >= 1 && j >= 1 && i + 1 < size && j + 1 < size)
      return lit_3x3_inside(map.faces[0], size, i, j, depth) / 9.0f;
    float sum = 0.0f;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) sum += lit(map.faces[0], size, i + di, j + dj, depth);
    return sum / 9.0f;
  }
  // Cube: find p's texel on its face, then send each tap along the face's axes as a direction
  // from the light, so a tap beyond the face's edge lands on the neighbouring face.
  glm::vec3 d = p - map.light_position;
  const ShadowFaceView& home = map.faces[cube_face_of(d)];
  float home_x, home_y, home_depth;
  if (!project(home, size, p, home_x, home_y, home_depth)) return 1.0f;
  const int ci = floor_to_int(home_x), cj = floor_to_int(home_y);
  if (ci >= 1 && cj >= 1 && ci + 1 < size && cj + 1 < size)
    return lit_3x3_inside(home, size, ci, cj, home_depth) / 9.0f;
  const float texel = 2.0f / float(size);
  float sum = 0.0f;
  for (int dj = -1; dj <= 1; ++dj) {
    for (int di = -1; di <= 1; ++di) {
      int i = ci + di, j = cj + dj;
      if (i >= 0 && j >= 0 && i < size && j < size) {
        sum += lit(home, size, i, j, home_depth);
        continue;
      }
      // The tap lies beyond the face's edge: send the tap texel's centre as a direction from
      // the light, find the face it lands on, and compare p's depth in that face there.
      float ts = (float(i) + 0.5f) * texel - 1.0f, tt = (float(j) + 0.5f) * texel - 1.0f;
      glm::vec3 tap = home.forward + ts * home.right - tt * home.up;
      const ShadowFaceView& face = map.faces[cube_face_of(tap)];
      float x, y, depth, tx, ty, unused;
      if (!project(face, size, p, x, y, depth)) {
        sum += 1.0f;
        continue;
      }
      project(face, size, map.light_position + tap, tx, ty, unused);
      sum += lit(face, size, std::clamp(floor_to_int(tx), 0, size - 1),
                 std::clamp(floor_to_int(ty), 0, size - 1), depth);
    }
  }
  return sum / 9.0f;
}

// Where a surface point with unit normal n is looked up: moved along n by kShadowNormalOffset
// texels (half a texel) scaled by sin(angle between n and l). Slope-scaled depth bias alone leaves
// speckled acne on curved surfaces near the terminator, where one texel spans a large depth range;
// moving the point off the surface by a texel's width, most where the light grazes, removes it
// without detaching contact shadows.
constexpr float kShadowNormalOffset = 0.5f;
FACET_HD inline glm::vec3 shadow_lookup_point(const ShadowMapView& map, glm::vec3 p, glm::vec3 n) {
  glm::vec3 l;
  float texel = map.texel_size;
  if (map.type == LightType::kDirectional) {
    l = -map.faces[0].forward;
  } else {
    glm::vec3 d = map.light_position - p;
    float distance = glm::length(d);
    if (!(distance > 0.0f)) return p;
    l = d / distance;
    texel *= distance;
  }
  float cos_angle = std::clamp(glm::dot(n, l), -1.0f, 1.0f);
  float sin_angle = std::sqrt(1.0f - cos_angle * cos_angle);
  return p + n * (kShadowNormalOffset * texel * sin_angle);
}

// One map per light of the scene. `views` must be refreshed (refresh_views) whenever the maps
// are redrawn; ShadowSource::maps points at them.
struct ShadowMapSet {
  std::vector<ShadowMap> maps;
  std::vector<ShadowMapView> views;
  void refresh_views();
};

}  // namespace facet
