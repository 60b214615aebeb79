// The plain data that flows between the stages of one frame (SPEC §6):
//   vertex → VertexBuffer → setup → TriangleSetup[] → bin → TileBins → raster → TileSamples
//   → shade → linear colour per pixel → resolve → Framebuffer.
// The numbers that bound the fixed-point maths live here, next to the types that depend on them.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "core/hd.h"

namespace facet {

// SPEC §4: vertices snap to 1/256 pixel.
constexpr int kSubpixelBits = 8;
constexpr int kSubpixelScale = 1 << kSubpixelBits;

// Triangles are clipped in homogeneous space to this many pixels beyond each side of the image
// (the guard band); inside it, no clipping at all. Snapped coordinates then stay below
// 2^(20+1+8) = 2^29 in magnitude (image size ≤ 16384 = 2^14 < 2^20), so edge-function
// coefficients stay below 2^30 and a*x + b*y + c below 2^61: exact in int64.
constexpr float kGuardBandPixels = float(1 << 20);

// Screen tiles of SPEC §6: triangles are binned into 64×64-pixel tiles, and a tile is the unit
// of work that raster and shade process (later: in parallel).
constexpr int kTileSize = 64;

constexpr uint32_t kNoTriangle = 0xFFFFFFFFu;

struct Object;

// One unit of the vertex stage's work: a range of an object's vertices or of its triangles.
struct VertexBlock {
  const Object* object;
  size_t vertex_base, triangle_base;  // the object's first vertex and triangle in the frame
  size_t begin, end;                  // vertex range (vertices) or triangle range
  bool vertices;
};

// Per-vertex outputs of the vertex stage, for every object's vertices in scene order.
struct VertexBuffer {
  std::vector<glm::vec4> clip;     // P · V · M · position
  std::vector<glm::vec3> world;    // M · position
  std::vector<glm::vec3> normal;   // inverse-transpose(M) · normal, normalised
  std::vector<glm::vec4> tangent;  // M · tangent, normalised; w: handedness (flipped if mirrored);
                                   // empty when no material has a normal map
  std::vector<glm::vec2> uv;
  // MeshGeometry::colors, white for meshes without; empty when no mesh of the scene has any.
  std::vector<glm::vec3> color;
  std::vector<VertexBlock> blocks;  // the vertex stage's scratch, kept between frames
  // Per scene object, the index of its first SourceTriangle; an object culled or hidden has
  // none, and the next object starts at the same index. Maps a triangle to its object id.
  std::vector<uint32_t> object_first_triangle;
};

// A submitted triangle: indices into VertexBuffer, its material, and whether its object's
// model matrix mirrors (negative determinant), which flips its winding (SPEC §3).
struct SourceTriangle {
  uint32_t v[3];
  uint32_t material;
  bool mirrored;
  bool alpha_tested;  // its material cuts it by alpha: the masked raster path
};

// A triangle ready to rasterize: one of the pieces of a SourceTriangle after clipping, snapped
// to the subpixel grid and oriented so that its inside is positive. Only what the raster stage
// reads per triangle is here (80 bytes, so that a tile's bin streams through the cache); what
// shading needs is in the TriangleAttributes of the same index.
struct TriangleSetup {
  // Left uninitialised (setup writes every field), so that sizing the frame's arrays costs no
  // memset: resize() would otherwise zero 80 bytes per triangle, serially, every pass.
  FACET_HD TriangleSetup() {}
  // Edge function of the edge opposite vertex k: E_k(x, y) = a[k]·x + b[k]·y + c[k] in subpixel
  // units, E_k = 2·area at vertex k, with the D3D10 top-left rule folded into c: c is one less
  // than the exact constant on an edge that is neither top nor left, so that "E_k ≥ 0" is the
  // whole coverage test (SPEC §4). |a|, |b| < 2^30 (kGuardBandPixels), so they fit 32 bits.
  int64_t c[3];
  int32_t a[3], b[3];
  int32_t min_x, min_y, max_x, max_y;  // pixel bounding box, inclusive, inside the image
  // Window depth is linear in screen space: z = z_ref + dz_dx·(x - x_ref) + dz_dy·(y - y_ref) in
  // subpixel units, around the centre (x_ref, y_ref) of pixel (min_x, min_y).
  float z_ref, dz_dx, dz_dy;
  uint32_t flags;  // kAlphaTested, and kNotTopLeft << k for each edge whose c was lowered
};
static_assert(sizeof(TriangleSetup) == 80, "keep the raster's per-triangle data small");
constexpr uint32_t kAlphaTested = 1u << 0;  // take the masked raster path
constexpr uint32_t kNotTopLeft = 1u << 1;   // bits 1..3: edge k is neither top nor left

FACET_HD inline int64_t depth_reference_x(const TriangleSetup& t) {
  return int64_t(t.min_x) * kSubpixelScale + kSubpixelScale / 2;
}
FACET_HD inline int64_t depth_reference_y(const TriangleSetup& t) {
  return int64_t(t.min_y) * kSubpixelScale + kSubpixelScale / 2;
}
// The exact edge constant, without the top-left adjustment, for interpolation.
FACET_HD inline int64_t edge_constant(const TriangleSetup& t, int k) {
  return t.c[k] + ((t.flags & (kNotTopLeft << k)) ? 1 : 0);
}

// What shading needs of a TriangleSetup beyond its edges: perspective-correct interpolation
// uses per vertex 1/w and the vertex's barycentrics in its SourceTriangle (clipping makes new
// vertices inside the source triangle).
struct TriangleAttributes {
  FACET_HD TriangleAttributes() {}  // as TriangleSetup: no memset when arrays are sized
  int64_t area2;                    // twice the area, subpixel² units, > 0
  float inv_w[3];
  glm::vec3 source_bary[3];
  uint32_t source;  // index into the frame's SourceTriangle list
  // The source triangle's material and vertices, copied so that shading a fragment takes one
  // load here instead of a second, dependent one into the SourceTriangles (each a cache miss).
  uint32_t material;
  uint32_t vertex[3];
  bool back_facing;  // seen from behind (kept only with cull none/front)
};
static_assert(sizeof(TriangleAttributes) == 80, "what shading reads per triangle");

// One tile's samples, as the raster writes them and shade and resolve read them: per sample the
// id (index into TriangleSetup[]) of the nearest triangle and its depth, for the kTileSize ×
// kTileSize grid pixels from (x0, y0), row by row. The image pass keeps one such tile per
// worker, reused tile after tile so that it stays in that core's cache; a shadow face stores
// its depth as consecutive tiles (shading/shadow_map.h).
struct TileSamples {
  int x0 = 0, y0 = 0;
  int samples = 1;
  uint32_t* ids = nullptr;  // null in depth-only passes
  float* depth = nullptr;
  FACET_HD size_t pixel(int x, int y) const { return size_t(y - y0) * kTileSize + (x - x0); }
};
constexpr size_t kTilePixels = size_t(kTileSize) * kTileSize;

// The samples of tile `tile` (row-major, tiles_x tiles a row) stored at ids and depth.
FACET_HD inline TileSamples tile_samples(int tile, int tiles_x, int samples, uint32_t* ids,
                                         float* depth) {
  return {(tile % tiles_x) * kTileSize, (tile / tiles_x) * kTileSize, samples, ids, depth};
}

// The whole sample grid's depth, for the resolve of an ssaa that does not divide kTileSize
// (its output pixels straddle tiles), and for tests.
struct VisibilityBuffer {
  int width = 0, height = 0, samples = 1;
  std::vector<float> depth;  // (y*width + x)*samples + s
};

// Tile bins: for each tile, the ids of the triangles that may touch it, in submission order.
struct TileBins {
  int tiles_x = 0, tiles_y = 0;
  std::vector<std::vector<uint32_t>> triangles;
  // Scratch of a parallel bin: per thread's range of ids, its own bins (kept between frames).
  std::vector<std::vector<std::vector<uint32_t>>> range_bins;
};

// MSAA sample offsets in 1/16 pixel from the pixel centre: the standard D3D patterns (SPEC §4).
struct SamplePattern {
  int count;
  int8_t offset[8][2];
};
constexpr int64_t kSampleUnit = kSubpixelScale / 16;  // pattern offsets are in 1/16 pixel
FACET_HD constexpr SamplePattern sample_pattern(int samples) {
  switch (samples) {
    case 2:
      return {2, {{4, 4}, {-4, -4}}};
    case 4:
      return {4, {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}}};
    case 8:
      return {8, {{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}}};
    default:
      return {1, {{0, 0}}};
  }
}

}  // namespace facet
