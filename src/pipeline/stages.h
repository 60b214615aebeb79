// The stage functions of one frame, in pipeline order; each is defined in the file named after
// it, and frame.cpp runs them. A stage reads the previous stage's output and writes its own.
#pragma once

#include <glm/mat4x4.hpp>

#include "pipeline/frame_data.h"
#include "pipeline/setup_triangle.h"
#include "pipeline/shade_pixel.h"
#include "pipeline/vertex_transform.h"
#include "scene/light_rig.h"
#include "scene/scene.h"
#include "shading/shadow_source.h"

namespace facet {

// What every stage of one frame needs to know about the view.
struct FrameView {
  int width = 0, height = 0;  // the sample grid: the image size times ssaa
  int samples = 1;            // msaa samples per pixel
  glm::mat4 view_projection{1.0f};
  glm::vec3 eye{0.0f};
  glm::vec3 forward{0.0f, 0.0f, -1.0f};  // the camera's axis, unit length
  CullMode cull = CullMode::kBack;
  // Slope-scaled depth bias, added to every sample's depth (shadow passes only; 0 otherwise):
  // constant + slope · max(|∂z/∂x|, |∂z/∂y|) per pixel, as glPolygonOffset does.
  float depth_bias_constant = 0.0f;
  float depth_bias_slope = 0.0f;
  // Depth-only passes (shadow maps) need clip positions and uvs (for the alpha test), not
  // world positions, normals or tangents.
  bool depth_only = false;
};

struct SetupCounts {
  uint64_t after_cull = 0;  // source triangles that survived object, frustum and face culling
  uint64_t after_clip = 0;  // pieces to rasterize
};

// vertex.cpp: transforms the vertices of every visible object not wholly outside the view and
// lists their triangles, in blocks spread over `threads` threads.
ObjectTransform object_transform(const glm::mat4& model);
void run_vertex(const SceneData& scene, const FrameView& view, int threads, VertexBuffer& vertices,
                std::vector<SourceTriangle>& triangles);

// setup.cpp: culls, clips against near/far and the guard band, snaps and builds edge and
// interpolation equations. Chunks of triangles are set up on `threads` threads, each into a
// region of the output arrays of its own (scratch kept between frames in `chunks`).
//
// The slots of the output arrays that hold pieces, as [begin, end) ranges in submission order:
// with one worker, one range; with several, chunk c's pieces stay where it wrote them, from slot
// c · kSetupRegion on, so that no join copies them (the copy, of arrays far larger than the
// cache, took a fifth of a large scene's setup on two threads). The rest of each region is never
// written nor read: every later stage reads pieces by the ids the bins hold. A chunk with more
// pieces than its region (heavy clipping) keeps the rest aside, and then the pieces are joined
// into one range after all.
struct PieceRange {
  uint32_t begin, end;
};
struct SetupChunks {
  // One chunk's output. A cache line of its own: the counts and vector headers change with every
  // piece, and two workers writing neighbouring chunks would otherwise pass the line between
  // their cores piece after piece (measured: the setup did not scale at all).
  struct alignas(64) Chunk {
    uint32_t in_region = 0;               // pieces written to the chunk's region
    std::vector<TriangleSetup> overflow;  // and those beyond it
    std::vector<TriangleAttributes> overflow_attributes;
    SetupCounts counts;
  };
  std::vector<Chunk> chunks;
  std::vector<SnappedVertex> snapped;  // snap_vertex of every vertex
  std::vector<PieceRange> ranges;      // run_setup's output: where the pieces are
  std::vector<TriangleSetup> joined;   // the join's arrays, swapped with the output
  std::vector<TriangleAttributes> joined_attributes;
};
constexpr uint32_t kSetupChunk = 1024;   // triangles per chunk
constexpr uint32_t kSetupRegion = 1152;  // slots per chunk: a piece each, and an eighth more
SetupParams setup_params(const FrameView& view);
SetupCounts run_setup(const VertexBuffer& vertices, const std::vector<SourceTriangle>& triangles,
                      const FrameView& view, int threads, SetupChunks& chunks,
                      std::vector<TriangleSetup>& out, std::vector<TriangleAttributes>& attributes);

// bin.cpp: sorts the ids of the pieces in `ranges` into 64×64 tiles, keeping submission order
// per tile, on up to `threads` threads; without ranges, every triangle.
void run_bin(const std::vector<TriangleSetup>& triangles, const std::vector<PieceRange>& ranges,
             const FrameView& view, int threads, TileBins& bins);
void run_bin(const std::vector<TriangleSetup>& triangles, const FrameView& view, int threads,
             TileBins& bins);

// geometry_pass.cpp: one pass's geometry — what vertex, setup and bin write for the image or
// for a shadow face, with their scratch (kept between frames) — and the ShadingData that the
// raster's alpha test and the shade stage read it through.
struct GeometryPass {
  VertexBuffer vertices;
  std::vector<SourceTriangle> sources;
  SetupChunks setup_chunks;
  std::vector<TriangleSetup> triangles;
  std::vector<TriangleAttributes> attributes;
  TileBins bins;
  ShadingData shading;  // over the vectors above and the texture views it was made with
};
struct GeometryTimes {
  double vertex_ms = 0, setup_ms = 0, bin_ms = 0;
  SetupCounts counts;
};
// vertex → setup → bin of `view` on `threads` workers into `pass`, and its ShadingData over
// `textures` (make_texture_views of the scene's), sampled with `filter` and `anisotropy`, lit by
// `lighting` (the frame's; a shadow pass, which shades nothing, gives none).
GeometryTimes run_geometry_pass(const SceneData& scene, const FrameLighting& lighting,
                                const FrameView& view, const std::vector<TextureView>& textures,
                                TextureFilter filter, int anisotropy, int threads,
                                GeometryPass& pass);

// shade.cpp: what a pass's ShadingData holds besides its arrays (lights, ambient, eye and
// sampling), the same on both backends, whose arrays are their own; and the CPU's, over the
// pass's vertex and setup outputs and the views of the scene's textures (make_texture_views).
ShadingData frame_shading_data(const FrameLighting& lighting, const FrameView& view,
                               TextureFilter filter, int anisotropy);
ShadingData make_shading_data(const SceneData& scene, const FrameLighting& lighting,
                              const VertexBuffer& vertices,
                              const std::vector<TriangleAttributes>& attributes,
                              const std::vector<TextureView>& views, const FrameView& view,
                              TextureFilter filter, int anisotropy);

// raster.cpp: clears the tile `out` (tile `tile` of a width × height sample grid) and
// rasterizes its bin into it; alpha-tested triangles keep only the pixels whose alpha at the
// centre is ≥ 0.5.
void run_raster_tile(int tile, const TileBins& bins, const std::vector<TriangleSetup>& triangles,
                     const ShadingData& alpha, int width, int height, const TileSamples& out);
// raster.cpp: the seed renderer's method, for bench/seed_method.cpp only: every pixel of
// the tile tested against every triangle of the frame (every piece in `ranges`), at the pixel
// centre, one sample.
void run_raster_tile_every_triangle(const std::vector<TriangleSetup>& triangles,
                                    const std::vector<PieceRange>& ranges, int width, int height,
                                    const TileSamples& out);
// shade.cpp: shades one tile: the MSAA-averaged linear colour of each of its pixels, into
// `linear` (kTilePixels, laid out as the tile's samples).
struct ShadeInputs {
  ShadingData data;
  const std::vector<TriangleSetup>* triangles;
  glm::vec3 background;
  ShadowSource shadows;
};
// V_i as the CPU's shade stage reads it: shadow maps, or Embree's rays (ray_shadows.h).
float cpu_shadow_visibility(const ShadowSource& source, int light, glm::vec3 p, glm::vec3 n);
void run_shade_tile(const ShadeInputs& in, int width, int height, const TileSamples& tile,
                    glm::vec3* linear);

// A rectangle of output pixels.
struct PixelRect {
  int x0, y0, x1, y1;  // [x0, x1) × [y0, y1)
};

// aov.cpp: the outputs of Aov other than colour, linear and window depth, for the output pixels
// whose sample-grid pixel at the centre lies in `tile` (a pixel of a grid of ssaa × ssaa
// samples has one in exactly one tile): from the triangle its sample nearest the centre holds.
struct AovInputs {
  const ShadingData* data;
  const TriangleSetup* triangles;
  const std::vector<uint32_t>* object_first_triangle;  // VertexBuffer's
  glm::vec3 eye, forward;
  int ssaa;
};
void run_aov_tile(const AovInputs& in, const TileSamples& tile, Framebuffer& out);
// What run_aov_tile writes where no triangle is, for the output pixels of `rect`: the outputs of
// a tile no triangle touches.
void fill_aov_background(const PixelRect& rect, Framebuffer& out);

// resolve.cpp: averages ssaa×ssaa blocks, applies exposure and sRGB, and writes the nearest
// covered depth per output pixel, for the output pixels in `rect` of a framebuffer that
// prepare_framebuffer sized (its image size, and the outputs options.aovs asks for).
void prepare_framebuffer(const RenderOptions& options, Framebuffer& out);
// What the resolve writes for an output pixel all of whose samples are background, and the
// fill of a rectangle (at most kTileSize wide) with it: the resolve of a tile no triangle
// touches, without its samples.
struct BackgroundPixel {
  uint8_t rgba8[4];
  float depth;
  float linear[3];
};
// What a resolve does to a pixel's samples besides averaging them (resolve_pixel.h).
struct ResolveOptions {
  int ssaa = 1;
  float exposure = 1.0f;
  bool transparent = false;  // the background is see-through (RenderOptions)
};
ResolveOptions resolve_options(const RenderOptions& options);
// ssaa must divide kTileSize, and samples be at most 8.
BackgroundPixel resolve_background(glm::vec3 background, int samples, const ResolveOptions& look);
void fill_background(const BackgroundPixel& pixel, const PixelRect& rect, Framebuffer& out);
// The resolve of the output pixels of one tile, from its samples and shaded colours (ssaa must
// divide kTileSize; `background` is resolve_background's pixel), and of any rectangle, from the
// whole sample grid's.
void run_resolve_tile(const TileSamples& tile, const glm::vec3* linear, const ResolveOptions& look,
                      const BackgroundPixel& background, const PixelRect& rect, Framebuffer& out);
void run_resolve(const std::vector<glm::vec3>& linear, const VisibilityBuffer& visibility,
                 const ResolveOptions& look, const PixelRect& rect, Framebuffer& out);

}  // namespace facet
